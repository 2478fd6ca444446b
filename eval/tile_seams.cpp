#include "eval/tile_seams.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace utx::eval {

using nlohmann::json;

int CellGrid::cell(double x, double y) const {
  const int i = std::clamp(static_cast<int>(std::floor((x - origin_x) / size)), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::floor((y - origin_y) / size)), 0, ny - 1);
  return j * nx + i;
}

namespace {

// Neighbouring points this many pixel footprints apart still lie on one surface: that covers
// ground seen up to about 80 degrees off its normal, while an occlusion edge in these scenes puts
// metres (tens of footprints) between them.
constexpr double kJoinFootprints = 8.0;

}  // namespace

SurfacePixels surface_pixels(const scene::Camera& camera, const scene::RayCaster& surface, const CellOf& cell_of) {
  const int w = camera.width(), h = camera.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const Eigen::Vector3f origin = camera.center().cast<float>();
  std::vector<Eigen::Vector3f> points(n, Eigen::Vector3f::Zero());
  std::vector<float> depth(n, std::numeric_limits<float>::infinity());
  SurfacePixels out;
  out.width = w;
  out.cells.assign(n, -1);
  out.joined_x.assign(n, 0);
  out.joined_y.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    std::vector<Eigen::Vector3f> origins, directions;
    std::vector<scene::RayHit> hits;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      origins.assign(w, origin);
      directions.resize(w);
      for (int x = 0; x < w; ++x) directions[x] = camera.unproject_direction({x + 0.5, y + 0.5}).cast<float>();
      surface.intersect_many(origins, directions, 0.0f, std::numeric_limits<float>::infinity(), hits);
      for (int x = 0; x < w; ++x) {
        if (!hits[x].hit()) continue;
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        depth[p] = hits[x].t;
        points[p] = origin + directions[x] * hits[x].t;
        out.cells[p] = cell_of(points[p].x(), points[p].y());
      }
    }
  });
  const double per_pixel = 1.0 / std::max(camera.intrinsics().fx, camera.intrinsics().fy);
  auto joined = [&](std::size_t p, std::size_t q) -> std::uint8_t {
    if (!std::isfinite(depth[p]) || !std::isfinite(depth[q])) return 0;
    const double footprint = std::max(depth[p], depth[q]) * per_pixel;
    return (points[p] - points[q]).norm() <= kJoinFootprints * footprint;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (x + 1 < w) out.joined_x[p] = joined(p, p + 1);
      if (y + 1 < h) out.joined_y[p] = joined(p, p + w);
    }
  return out;
}

void SeamSums::add(const ImagePair& pair, const SurfacePixels& surface, const std::array<double, 3>& gain,
                   const SeamOptions& options) {
  const int w = pair.width, h = pair.height;
  const int band = options.band_px, offset = options.offset_px, span = options.span_px;
  const std::vector<int>& cells = surface.cells;
  const std::vector<float> errors = pixel_errors(pair, gain);
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = at(x, y);
      if (!pair.valid[p] || cells[p] < 0) continue;
      bool near_border = false;
      for (int dy = -band; dy <= band && !near_border; ++dy)
        for (int dx = -band; dx <= band && !near_border; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && cells[at(xx, yy)] >= 0 && cells[at(xx, yy)] != cells[p]) near_border = true;
        }
      (near_border ? band_error_ : other_error_) += errors[p];
      ++(near_border ? band_pixels_ : other_pixels_);
    }
  }
  // Colour jump: where neighbours lie in different cells, compare the pixels `offset`,
  // `offset + 1`, ... `offset + span - 1` away on each side, so the jump is seen wherever the
  // tiles' overlap puts it. A tile step is the same at every offset, while the texture detail and
  // the result's pixel noise it is measured against average out over `span` times more samples.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int x1 = x + dx, y1 = y + dy;
        if (x1 >= w || y1 >= h) continue;
        const int ca = cells[at(x, y)], cb = cells[at(x1, y1)];
        if (ca < 0 || cb < 0 || ca == cb) continue;
        // Signed and oriented by cell id: texture detail averages out, a colour step does not.
        const double sign = ca < cb ? 1.0 : -1.0;
        Border& border = borders_[{std::min(ca, cb), std::max(ca, cb)}];
        for (int o = offset; o < offset + span; ++o) {
          const int xa = x - o * dx, ya = y - o * dy, xb = x1 + o * dx, yb = y1 + o * dy;
          if (xa < 0 || ya < 0 || xb >= w || yb >= h) break;
          // The surface must run on from a across the border to b.
          if (!surface.connected(xa, ya, 2 * o + 1, dx, dy)) break;
          const std::size_t a = at(xa, ya), b = at(xb, yb);
          if (cells[a] != ca || cells[b] != cb || !pair.valid[a] || !pair.valid[b]) continue;
          for (int c = 0; c < 3; ++c) {
            border.result[c] += sign * gain[c] * (pair.result[a * 3 + c] - pair.result[b * 3 + c]);
            border.reference[c] += sign * (pair.reference[a * 3 + c] - pair.reference[b * 3 + c]);
          }
          ++border.pairs;
        }
        // Control: the pair moved `shift` px into cell a, then into cell b.
        const int shift = 2 * (offset + span);
        for (const auto& [s, cell] : {std::pair{-shift, ca}, std::pair{shift, cb}}) {
          for (int o = offset; o < offset + span; ++o) {
            const int xa = x + (s - o) * dx, ya = y + (s - o) * dy, xb = x1 + (s + o) * dx, yb = y1 + (s + o) * dy;
            if (xa < 0 || ya < 0 || xb >= w || yb >= h || xb < 0 || yb < 0 || xa >= w || ya >= h) break;
            if (!surface.connected(xa, ya, 2 * o + 1, dx, dy)) break;
            const std::size_t a = at(xa, ya), b = at(xb, yb);
            if (cells[a] != cell || cells[b] != cell || !pair.valid[a] || !pair.valid[b]) continue;
            for (int c = 0; c < 3; ++c)
              border.control[c] += sign * (gain[c] * (pair.result[a * 3 + c] - pair.result[b * 3 + c]) -
                                           (pair.reference[a * 3 + c] - pair.reference[b * 3 + c]));
            ++border.control_pairs;
          }
        }
      }
    }
  }
}

json SeamSums::to_json(const SeamOptions& options) const {
  const double band = band_pixels_ ? band_error_ / band_pixels_ : 0;
  const double other = other_pixels_ ? other_error_ / other_pixels_ : 0;
  // Mean colour step across each border (mean of the channels' absolute mean differences),
  // weighted by the border's pixel pairs; the excess is the step the reference does not have.
  double jump = 0, reference_jump = 0, excess = 0, control = 0;
  std::size_t jump_pairs = 0, control_pairs = 0;
  json per_border = json::array();
  for (const auto& [cells_of_border, b] : borders_) {
    if (b.pairs == 0) continue;  // cells that touch only where no offset pixel is usable
    double r = 0, t = 0, e = 0;
    for (int c = 0; c < 3; ++c) {
      r += std::fabs(b.result[c] / b.pairs) / 3;
      t += std::fabs(b.reference[c] / b.pairs) / 3;
      e += std::fabs((b.result[c] - b.reference[c]) / b.pairs) / 3;
    }
    jump += r * b.pairs, reference_jump += t * b.pairs, excess += e * b.pairs, jump_pairs += b.pairs;
    double k = 0;
    for (int c = 0; c < 3 && b.control_pairs; ++c) k += std::fabs(b.control[c] / b.control_pairs) / 3;
    control += k * b.control_pairs, control_pairs += b.control_pairs;
    per_border.push_back({{"cells", {cells_of_border.first, cells_of_border.second}}, {"jump", r}, {"truth_jump", t},
                          {"jump_excess", e}, {"pairs", b.pairs}, {"control_excess", k},
                          {"control_pairs", b.control_pairs}});
  }
  if (jump_pairs) jump /= jump_pairs, reference_jump /= jump_pairs, excess /= jump_pairs;
  if (control_pairs) control /= control_pairs;
  return {{"border_band_px", options.band_px}, {"border_error", band}, {"other_error", other},
          {"seam_error_ratio", other > 0 ? band / other : 0.0}, {"border_pixels", band_pixels_},
          {"jump", jump}, {"truth_jump", reference_jump}, {"jump_excess", excess}, {"jump_pairs", jump_pairs},
          {"control_excess", control}, {"control_pairs", control_pairs}, {"borders", per_border}};
}

}  // namespace utx::eval
