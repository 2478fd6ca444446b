#include "nodes/photo_consistency/color_outliers.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace utx::nodes {
namespace {

struct Moments {
  int count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();

  void add(const Eigen::Vector3d& c, double sign) {
    count += sign > 0 ? 1 : -1;
    sum += sign * c;
    outer += sign * c * c.transpose();
  }
};

// The Cholesky factor L of a symmetric positive definite 3 x 3 matrix, written out: this runs once
// per candidate view of every face (leave-one-out), where a general factorisation's loops and
// checks cost more than the arithmetic.
class Cholesky3 {
 public:
  // False unless the matrix is positive definite with every pivot above 1e-9: a smaller pivot
  // means the inverse is unstable (all inliers on a line or a plane).
  bool compute(const Eigen::Matrix3d& a) {
    constexpr double kMinPivot = 1e-9;
    const double d0 = a(0, 0);
    if (!(d0 > kMinPivot * kMinPivot)) return false;
    l00_ = std::sqrt(d0);
    l10_ = a(1, 0) / l00_;
    l20_ = a(2, 0) / l00_;
    const double d1 = a(1, 1) - l10_ * l10_;
    if (!(d1 > kMinPivot * kMinPivot)) return false;
    l11_ = std::sqrt(d1);
    l21_ = (a(2, 1) - l20_ * l10_) / l11_;
    const double d2 = a(2, 2) - l20_ * l20_ - l21_ * l21_;
    if (!(d2 > kMinPivot * kMinPivot)) return false;
    l22_ = std::sqrt(d2);
    return true;
  }
  // d^T A^-1 d = |L^-1 d|^2.
  double mahalanobis_sq(const Eigen::Vector3d& d) const {
    const double y0 = d.x() / l00_;
    const double y1 = (d.y() - l10_ * y0) / l11_;
    const double y2 = (d.z() - l20_ * y0 - l21_ * y1) / l22_;
    return y0 * y0 + y1 * y1 + y2 * y2;
  }

 private:
  double l00_ = 1, l10_ = 0, l11_ = 1, l20_ = 0, l21_ = 0, l22_ = 1;
};

// Mean and (unbiased) covariance of the moments; false when they do not define a Gaussian.
bool gaussian_of(const Moments& m, double variance_floor, Eigen::Vector3d& mean, Cholesky3& factor) {
  if (m.count < 2) return false;
  mean = m.sum / m.count;
  Eigen::Matrix3d covariance = (m.outer - m.count * mean * mean.transpose()) / (m.count - 1);
  covariance.diagonal().array() += variance_floor;
  return factor.compute(covariance);
}

}  // namespace

ColorOutlierResult find_color_outliers(std::span<const Eigen::Vector3f> colors,
                                       std::span<const std::uint8_t> usable, const ColorOutlierOptions& options) {
  const std::size_t n = colors.size();
  ColorOutlierResult result;
  result.inlier.assign(usable.begin(), usable.end());
  auto count_of = [](const std::vector<std::uint8_t>& flags) {
    return static_cast<int>(std::count(flags.begin(), flags.end(), std::uint8_t{1}));
  };
  if (count_of(result.inlier) < options.min_inliers) return result;

  // Scratch reused across the faces a thread handles (no allocation per face).
  thread_local std::vector<Eigen::Vector3d> c;
  thread_local std::vector<std::uint8_t> next;
  c.resize(n);
  next.resize(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = colors[i].cast<double>();

  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Moments all;
    for (std::size_t i = 0; i < n; ++i)
      if (result.inlier[i]) all.add(c[i], 1);
    // The statistics of all inliers serve every view judged against them (outliers, or every view
    // without leave-one-out): computed once per iteration, when first needed.
    int all_state = -1;  // -1 not computed, 0 degenerate, 1 valid
    Eigen::Vector3d all_mean;
    Cholesky3 all_factor;
    bool degenerate = false;
    for (std::size_t i = 0; i < n && !degenerate; ++i) {
      next[i] = 0;
      if (!usable[i]) continue;
      double mahalanobis_sq = 0;
      if (options.leave_one_out && result.inlier[i]) {
        Moments m = all;
        m.add(c[i], -1);
        Eigen::Vector3d mean;
        Cholesky3 factor;
        if (!gaussian_of(m, options.variance_floor, mean, factor)) {
          degenerate = true;
          break;
        }
        const Eigen::Vector3d d = c[i] - mean;
        mahalanobis_sq = factor.mahalanobis_sq(d);
      } else {
        if (all_state < 0) all_state = gaussian_of(all, options.variance_floor, all_mean, all_factor) ? 1 : 0;
        if (all_state == 0) {
          degenerate = true;
          break;
        }
        const Eigen::Vector3d d = c[i] - all_mean;
        mahalanobis_sq = all_factor.mahalanobis_sq(d);
      }
      next[i] = std::exp(-0.5 * mahalanobis_sq) > options.gauss_threshold ? 1 : 0;
    }
    if (degenerate || count_of(next) < options.min_inliers) break;
    result.iterations = iteration + 1;
    if (next == result.inlier) break;
    result.inlier = next;
  }
  return result;
}

}  // namespace utx::nodes
