#include "synth/world.h"

#include <algorithm>
#include <cmath>

#include "synth/rng.h"

namespace utx::synth {

void TileGrid::cell_of(double x, double y, int& i, int& j) const {
  i = std::clamp(static_cast<int>(std::floor((x - origin_x) / tile_size)), 0, nx - 1);
  j = std::clamp(static_cast<int>(std::floor((y - origin_y) / tile_size)), 0, ny - 1);
}

namespace {

double smooth(double t) { return t * t * (3 - 2 * t); }

// Value noise on the integer lattice, in [0, 1].
double value_noise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t a, std::int64_t b) {
    const std::uint64_t h = hash_combine(seed, hash_combine(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)));
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
  };
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double a = lattice(ix, iy), b = lattice(ix + 1, iy), c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

Eigen::Vector3f lerp(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float t) { return a + (b - a) * t; }

// 0 -> 1 over 8 cm around signed distance 0 (positive inside): detail edges are sharp at photo
// resolution but not infinitely, so a texture of finite resolution can reproduce them.
float edge(double signed_distance) {
  return static_cast<float>(smooth(std::clamp(signed_distance / 0.08 + 0.5, 0.0, 1.0)));
}

}  // namespace

World::World(const Preset& preset, std::uint64_t seed) : preset_(preset), seed_(seed) {
  grid_.tile_size = preset.tile_size;
  grid_.nx = preset.tiles_x;
  grid_.ny = preset.tiles_y;
  grid_.origin_x = -0.5 * grid_.nx * grid_.tile_size;
  grid_.origin_y = -0.5 * grid_.ny * grid_.tile_size;

  Rng rng(seed, Stream::Terrain);
  const int hill_count = 2 * grid_.nx * grid_.ny + 2;
  for (int h = 0; h < hill_count; ++h) {
    hills_.push_back({rng.uniform(grid_.x_min(), grid_.x_max()), rng.uniform(grid_.y_min(), grid_.y_max()),
                      rng.uniform(0.3, 0.8) * grid_.tile_size, rng.uniform(-2.0, 6.0)});
  }
  place_buildings();
  build_lookup();
}

double World::terrain_height(double x, double y) const {
  double z = 0;
  for (const Hill& h : hills_) {
    const double d2 = ((x - h.x) * (x - h.x) + (y - h.y) * (y - h.y)) / (h.radius * h.radius);
    z += h.height * std::exp(-d2);
  }
  return z;
}

void World::place_buildings() {
  const double s = grid_.tile_size;
  for (int tj = 0; tj < grid_.ny; ++tj) {
    for (int ti = 0; ti < grid_.nx; ++ti) {
      Rng rng(seed_, Stream::Buildings, static_cast<std::uint64_t>(tj * grid_.nx + ti));
      const double cx0 = grid_.origin_x + ti * s, cy0 = grid_.origin_y + tj * s;
      auto try_add = [&](double x0, double y0, double w, double d, double height) {
        const double x1 = x0 + w, y1 = y0 + d;
        // Stay inside the tile cell (never straddle a border) and keep a street between buildings.
        if (x0 < cx0 + 0.5 || y0 < cy0 + 0.5 || x1 > cx0 + s - 0.5 || y1 > cy0 + s - 0.5) return false;
        for (const Building& b : buildings_) {
          if (x0 < b.x1 + 3 && b.x0 < x1 + 3 && y0 < b.y1 + 3 && b.y0 < y1 + 3) return false;
        }
        double base = 1e30, top = -1e30;
        for (int k = 0; k <= 4; ++k) {
          for (int l = 0; l <= 4; ++l) {
            const double z = terrain_height(x0 + w * k / 4, y0 + d * l / 4);
            base = std::min(base, z);
            top = std::max(top, z);
          }
        }
        const float hue = static_cast<float>(rng.uniform());
        // Distinct, saturated roof colours: red, green, blue mixtures far from the ground's.
        Eigen::Vector3f roof(0.5f + 0.4f * std::cos(6.2832f * hue), 0.5f + 0.4f * std::cos(6.2832f * (hue - 0.333f)),
                             0.5f + 0.4f * std::cos(6.2832f * (hue - 0.667f)));
        const float grey = static_cast<float>(rng.uniform(0.45, 0.75));
        buildings_.push_back({x0, y0, x1, y1, base - 0.5, top + height, roof, Eigen::Vector3f(grey, grey * 0.95f, grey * 0.9f)});
        return true;
      };
      // Two buildings right beside this cell's +x and +y borders: oblique photos from the
      // neighbour see ground there that these hide (the paper's Figure 3 case).
      const double w = rng.uniform(0.15, 0.25) * s, d = rng.uniform(0.15, 0.25) * s;
      try_add(cx0 + s - 0.6 - w, cy0 + rng.uniform(0.1, 0.5) * s, w, d, rng.uniform(0.25, 0.5) * s);
      try_add(cx0 + rng.uniform(0.1, 0.5) * s, cy0 + s - 0.6 - d, d, w, rng.uniform(0.25, 0.5) * s);
      for (int attempt = 0, placed = 2; attempt < 50 && placed < preset_.buildings_per_tile; ++attempt) {
        const double bw = rng.uniform(0.08, 0.2) * s, bd = rng.uniform(0.08, 0.2) * s;
        const double h = rng.uniform(0.05, 0.4) * s;
        if (try_add(cx0 + rng.uniform(0, s - bw), cy0 + rng.uniform(0, s - bd), bw, bd, h)) ++placed;
      }
    }
  }
}

void World::build_lookup() {
  lookup_nx_ = static_cast<int>(std::ceil((grid_.x_max() - grid_.x_min()) / lookup_cell_)) + 1;
  lookup_ny_ = static_cast<int>(std::ceil((grid_.y_max() - grid_.y_min()) / lookup_cell_)) + 1;
  lookup_.assign(static_cast<std::size_t>(lookup_nx_) * lookup_ny_, {});
  for (int b = 0; b < static_cast<int>(buildings_.size()); ++b) {
    const Building& bd = buildings_[b];
    const int i0 = std::max(0, static_cast<int>((bd.x0 - 1 - grid_.x_min()) / lookup_cell_));
    const int i1 = std::min(lookup_nx_ - 1, static_cast<int>((bd.x1 + 1 - grid_.x_min()) / lookup_cell_));
    const int j0 = std::max(0, static_cast<int>((bd.y0 - 1 - grid_.y_min()) / lookup_cell_));
    const int j1 = std::min(lookup_ny_ - 1, static_cast<int>((bd.y1 + 1 - grid_.y_min()) / lookup_cell_));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) lookup_[static_cast<std::size_t>(j) * lookup_nx_ + i].push_back(b);
  }
}

int World::building_at(double x, double y, double margin) const {
  const int i = static_cast<int>(std::floor((x - grid_.x_min()) / lookup_cell_));
  const int j = static_cast<int>(std::floor((y - grid_.y_min()) / lookup_cell_));
  if (i < 0 || j < 0 || i >= lookup_nx_ || j >= lookup_ny_) return -1;
  for (int b : lookup_[static_cast<std::size_t>(j) * lookup_nx_ + i]) {
    const Building& bd = buildings_[b];
    if (x >= bd.x0 - margin && x <= bd.x1 + margin && y >= bd.y0 - margin && y <= bd.y1 + margin) return b;
  }
  return -1;
}

Eigen::Vector3f World::ground_albedo(double x, double y) const {
  const std::uint64_t s = hash_combine(seed_, static_cast<std::uint64_t>(Stream::Albedo));
  // Large patches of grass and soil, then fine noise, spots and painted lines on top.
  const float patch = static_cast<float>(value_noise(s, x / 9.0, y / 9.0));
  Eigen::Vector3f c = lerp(Eigen::Vector3f(0.18f, 0.36f, 0.12f), Eigen::Vector3f(0.45f, 0.36f, 0.24f), smooth(patch));
  const float fine = static_cast<float>(value_noise(s + 1, x / 0.35, y / 0.35) - 0.5);
  c *= 1.0f + 0.35f * fine;
  const double spot_cell = 2.5;
  const double sx = std::floor(x / spot_cell), sy = std::floor(y / spot_cell);
  const std::uint64_t h = hash_combine(s + 2, hash_combine(static_cast<std::uint64_t>(static_cast<std::int64_t>(sx)),
                                                           static_cast<std::uint64_t>(static_cast<std::int64_t>(sy))));
  if ((h & 3) == 0) {  // a quarter of the cells hold a dark or light spot
    const double px = (sx + 0.2 + 0.6 * ((h >> 8) & 255) / 255.0) * spot_cell;
    const double py = (sy + 0.2 + 0.6 * ((h >> 16) & 255) / 255.0) * spot_cell;
    const double r = 0.15 + 0.3 * ((h >> 24) & 255) / 255.0;
    const double d = std::sqrt((x - px) * (x - px) + (y - py) * (y - py));
    const Eigen::Vector3f spot = ((h >> 32) & 1) ? Eigen::Vector3f(0.85f, 0.82f, 0.7f) : Eigen::Vector3f(0.06f, 0.05f, 0.05f);
    c = lerp(c, spot, edge(r - d));
  }
  // Painted lines: 0.3 m wide, every 7 m in x and every 11 m in y, like road markings; placed
  // off the tile borders so borders are not special.
  const double lx = x - 2.3 - 7.0 * std::floor((x - 2.3) / 7.0), ly = y - 4.1 - 11.0 * std::floor((y - 4.1) / 11.0);
  const float line = std::max(edge(0.15 - std::fabs(lx - 0.15)), edge(0.15 - std::fabs(ly - 0.15)));
  c = lerp(c, Eigen::Vector3f(0.9f, 0.88f, 0.8f), line);
  return c.cwiseMax(0.0f).cwiseMin(1.0f);
}

Eigen::Vector3f World::albedo(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
  const int b = building_at(point.x(), point.y(), 0.05);
  if (b >= 0) {
    const Building& bd = buildings_[b];
    const bool above_ground = point.z() > terrain_height(point.x(), point.y()) + 0.3;
    if (above_ground && normal.z() > 0.7) {
      // Roof: the building's colour with ridges every metre so misplaced roof texture shows.
      const double along = std::fmod(std::fabs(point.x() - bd.x0), 1.0);
      return bd.roof_albedo * (1.0f - 0.3f * edge(0.075 - std::fabs(along - 0.075)));
    }
    if (above_ground) {
      const double along = std::fabs(normal.x()) > std::fabs(normal.y()) ? point.y() : point.x();
      const double u = std::fmod(std::fabs(along), 2.0), v = std::fmod(std::fabs(point.z() - bd.base_z), 3.0);
      const float window = std::min(edge(0.4 - std::fabs(u - 0.4)), edge(0.9 - std::fabs(v - 2.1)));
      return lerp(bd.wall_albedo, Eigen::Vector3f(0.12f, 0.15f, 0.2f), window);
    }
  }
  return ground_albedo(point.x(), point.y());
}

Eigen::Vector3f World::shading(const Eigen::Vector3d& normal) const {
  const float lambert = static_cast<float>(std::max(0.0, normal.dot(sun_.direction)));
  const float sky = static_cast<float>(0.5 * (1.0 + normal.z()));
  return sun_.sun_radiance * lambert + sun_.sky_radiance * sky;
}

}  // namespace utx::synth
