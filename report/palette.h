#pragma once
// Distinct, stable colours for labels (photos), so a patch map reads at a glance.

#include <cstdint>

#include <Eigen/Core>

namespace utx::report {

// Linear RGB; neighbouring labels get far-apart hues (golden-ratio steps), label < 0 is magenta.
Eigen::Vector3f label_colour(std::int64_t label);

}  // namespace utx::report
