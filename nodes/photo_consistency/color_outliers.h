#pragma once
// Waechter's photo-consistency test (MVS-Texturing; seed 001 §3.2.3): the views of a face that see
// a colour unlike the others (a pedestrian, a car, a wrong photo) are outliers. Iterative mean
// shift: all usable views start as inliers; the inliers' mean colour and covariance give a
// Gaussian; the views whose (unnormalised) Gaussian value exceeds the threshold become the new
// inliers; repeat.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace utx::nodes {

struct ColorOutlierOptions {
  double gauss_threshold = 6e-3;  // on exp(-d^2 / 2), d the Mahalanobis distance
  int max_iterations = 10;
  int min_inliers = 4;            // fewer views than this: no test; an update leaving fewer is refused
  // Added to the covariance diagonal: the colour noise of views that agree perfectly.
  double variance_floor = 1e-4;
  // Judge each inlier against the statistics of the *other* inliers. With its own colour in the
  // statistics a view's Mahalanobis distance is at most (n-1)/sqrt(n), so with fewer than 12
  // views the plain test can never reject a single outlier (n = 6: exp(-25/12) = 0.12 > 6e-3).
  bool leave_one_out = true;
};

struct ColorOutlierResult {
  std::vector<std::uint8_t> inlier;  // one per input colour
  int iterations = 0;
};

// `usable[i] == 0` marks a view without a meaningful colour (its projection left the photo): it is
// never an inlier and takes no part in the statistics.
ColorOutlierResult find_color_outliers(std::span<const Eigen::Vector3f> colors,
                                       std::span<const std::uint8_t> usable, const ColorOutlierOptions& options);

}  // namespace utx::nodes
