#include "nodes/photo_consistency/color_outliers.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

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

// Mean and (unbiased) covariance of the moments; false when they do not define a Gaussian.
bool gaussian_of(const Moments& m, double variance_floor, Eigen::Vector3d& mean, Eigen::LLT<Eigen::Matrix3d>& llt) {
  if (m.count < 2) return false;
  mean = m.sum / m.count;
  Eigen::Matrix3d covariance = (m.outer - m.count * mean * mean.transpose()) / (m.count - 1);
  covariance.diagonal().array() += variance_floor;
  llt.compute(covariance);
  if (llt.info() != Eigen::Success) return false;
  // A pivot this small means the inverse is unstable (all inliers on a line or a plane).
  const double min_pivot = llt.matrixL().toDenseMatrix().diagonal().minCoeff();
  return min_pivot > 1e-9;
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
    Eigen::LLT<Eigen::Matrix3d> all_llt;
    bool degenerate = false;
    for (std::size_t i = 0; i < n && !degenerate; ++i) {
      next[i] = 0;
      if (!usable[i]) continue;
      double mahalanobis_sq = 0;
      if (options.leave_one_out && result.inlier[i]) {
        Moments m = all;
        m.add(c[i], -1);
        Eigen::Vector3d mean;
        Eigen::LLT<Eigen::Matrix3d> llt;
        if (!gaussian_of(m, options.variance_floor, mean, llt)) {
          degenerate = true;
          break;
        }
        const Eigen::Vector3d d = c[i] - mean;
        mahalanobis_sq = d.dot(llt.solve(d));
      } else {
        if (all_state < 0) all_state = gaussian_of(all, options.variance_floor, all_mean, all_llt) ? 1 : 0;
        if (all_state == 0) {
          degenerate = true;
          break;
        }
        const Eigen::Vector3d d = c[i] - all_mean;
        mahalanobis_sq = d.dot(all_llt.solve(d));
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
