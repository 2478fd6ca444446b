#pragma once
// MVCInterpolate: inner-vertex colour adjustments of each texture patch by mean value coordinates.

namespace utx::graph {
class Registry;
}

namespace utx::nodes {

void register_mvc_interpolate(graph::Registry& registry);

}  // namespace utx::nodes
