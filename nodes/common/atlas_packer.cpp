#include "nodes/common/atlas_packer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace utx::nodes {

std::uint64_t ColumnProfile::texels() const {
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < top.size(); ++i) n += static_cast<std::uint64_t>(std::max(0, bottom[i] - top[i]));
  return n;
}

ColumnProfile ColumnProfile::rectangle(int width, int height) {
  ColumnProfile p;
  p.width = width;
  p.height = height;
  p.top.assign(static_cast<std::size_t>(std::max(width, 0)), 0);
  p.bottom.assign(static_cast<std::size_t>(std::max(width, 0)), height);
  return p;
}

ColumnProfile dilated_column_profile(const std::vector<std::uint8_t>& covered, int width, int height, int padding) {
  // Per column the first and last covered row; the dilation reaches `padding` columns and rows
  // further, so each column's span is the extreme rows of its neighbourhood, widened.
  std::vector<int> first(static_cast<std::size_t>(width), height), last(static_cast<std::size_t>(width), -1);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      if (covered[static_cast<std::size_t>(j) * width + i]) {
        const std::size_t c = static_cast<std::size_t>(i);
        first[c] = std::min(first[c], j);
        last[c] = std::max(last[c], j);
      }
  ColumnProfile profile;
  profile.width = width;
  profile.height = height;
  profile.top.assign(static_cast<std::size_t>(width), 0);
  profile.bottom.assign(static_cast<std::size_t>(width), 0);
  for (int i = 0; i < width; ++i) {
    int lo = height, hi = -1;
    for (int c = std::max(0, i - padding); c <= std::min(width - 1, i + padding); ++c) {
      lo = std::min(lo, first[static_cast<std::size_t>(c)]);
      hi = std::max(hi, last[static_cast<std::size_t>(c)]);
    }
    if (hi < 0) continue;  // nothing within reach: the column stays empty
    profile.top[static_cast<std::size_t>(i)] = std::max(0, lo - padding);
    profile.bottom[static_cast<std::size_t>(i)] = std::min(height, hi + padding + 1);
  }
  return profile;
}

namespace {

struct Interval {
  int begin, end;  // rows [begin, end)
};

// What the page holds, column by column: sorted, disjoint intervals of claimed rows. A shape fits
// at (x, y) when each of its column spans, moved there, misses every interval of its column.
class ColumnOccupancy {
 public:
  ColumnOccupancy(int width, int height_limit)
      : columns_(static_cast<std::size_t>(width)), height_limit_(height_limit) {}

  int width() const { return static_cast<int>(columns_.size()); }
  int used_height() const { return used_height_; }

  // The lowest y at which the shape fits with its left edge at x, or kNone if it fits nowhere
  // at or below `bound`. Each collision moves the shape just past the interval it hit, which any
  // fitting position must also clear, so the first position without a collision is the lowest.
  int lowest_fit(const ColumnProfile& s, int reach, int x, int bound) const {
    int y = 0;
    for (bool moved = true; moved;) {
      moved = false;
      for (std::size_t k = 0; k < static_cast<std::size_t>(s.width); ++k) {
        if (s.top[k] >= s.bottom[k]) continue;
        const std::vector<Interval>& column = columns_[static_cast<std::size_t>(x) + k];
        const int lo = y + s.top[k], hi = y + s.bottom[k];
        const auto hit = std::upper_bound(column.begin(), column.end(), lo,
                                          [](int row, const Interval& in) { return row < in.end; });
        if (hit == column.end() || hit->begin >= hi) continue;
        y = hit->end - s.top[k];
        if (y > bound || y + reach > height_limit_) return kNone;
        moved = true;
      }
    }
    return y;
  }

  // Whether a full w x h rectangle fits at (x, y); if not, `skip` is how far right it must move
  // at least (its rightmost blocked column plus one).
  bool rectangle_fits(int x, int y, int w, int h, int& skip) const {
    for (int i = w - 1; i >= 0; --i) {
      const std::vector<Interval>& column = columns_[static_cast<std::size_t>(x + i)];
      const auto hit = std::upper_bound(column.begin(), column.end(), y,
                                        [](int row, const Interval& in) { return row < in.end; });
      if (hit != column.end() && hit->begin < y + h) {
        skip = i + 1;
        return false;
      }
    }
    return true;
  }

  void occupy(const ColumnProfile& s, int x, int y) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(s.width); ++k) {
      if (s.top[k] >= s.bottom[k]) continue;
      std::vector<Interval>& column = columns_[static_cast<std::size_t>(x) + k];
      Interval in{y + s.top[k], y + s.bottom[k]};
      used_height_ = std::max(used_height_, in.end);
      auto at = std::lower_bound(column.begin(), column.end(), in.begin,
                                 [](const Interval& c, int row) { return c.end < row; });
      // Merge with the neighbours it touches, so the lists stay short.
      auto last = at;
      while (last != column.end() && last->begin <= in.end) {
        in.begin = std::min(in.begin, last->begin);
        in.end = std::max(in.end, last->end);
        ++last;
      }
      at = column.erase(at, last);
      column.insert(at, in);
    }
  }

  static constexpr int kNone = std::numeric_limits<int>::max();

 private:
  std::vector<std::vector<Interval>> columns_;
  int height_limit_;
  int used_height_ = 0;
};

int reach_of(const ColumnProfile& s) {
  int reach = 0;
  for (std::size_t k = 0; k < s.bottom.size(); ++k)
    if (s.top[k] < s.bottom[k]) reach = std::max(reach, s.bottom[k]);
  return reach;
}

bool is_full_rectangle(const ColumnProfile& s) {
  for (std::size_t k = 0; k < s.top.size(); ++k)
    if (s.top[k] != 0 || s.bottom[k] != s.height) return false;
  return true;
}

// The lowest position (ties: leftmost) over all x. Wide shapes are tried at a stride first and then
// at every column around the best stride position, which keeps the search linear in the page width.
bool find_lowest(const ColumnOccupancy& page, const ColumnProfile& s, int reach, int& best_x, int& best_y) {
  const int last_x = page.width() - s.width;
  if (last_x < 0) return false;
  int found = ColumnOccupancy::kNone;
  const auto try_x = [&](int x) {
    const int y = page.lowest_fit(s, reach, x, found == ColumnOccupancy::kNone ? found : found - 1);
    if (y < found || (y == found && x < best_x)) {
      found = y;
      best_x = x;
    }
  };
  const int stride = std::max(1, s.width / 8);
  for (int x = 0; x <= last_x; x += stride) try_x(x);
  if (stride > 1 && found != ColumnOccupancy::kNone) {
    const int centre = best_x;
    for (int x = std::max(0, centre - stride + 1); x <= std::min(last_x, centre + stride - 1); ++x) {
      // The bound excludes ties, so a tie to the left is checked explicitly.
      const int y = page.lowest_fit(s, reach, x, found);
      if (y < found || (y == found && x < best_x)) {
        found = y;
        best_x = x;
      }
    }
  }
  if (found == ColumnOccupancy::kNone) return false;
  best_y = found;
  return true;
}

struct PageAttempt {
  std::vector<std::size_t> placed;  // indices into the order given
  std::vector<Placement> where;
  int width = 0, height = 0;
};

// Shapes that are full rectangles of one size, in numbers, are placed by one raster sweep (for
// identical rectangles the lowest-leftmost position of the next one always comes after the last
// one's), everything else by the search above.
constexpr std::size_t kSweepCount = 64;

// A page whose shapes cover less than this is packed again at the widths below (times the first).
constexpr double kLooseFill = 0.85;
constexpr double kWidthFactors[] = {0.7, 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.35, 1.5};

PageAttempt pack_page(const std::vector<ColumnProfile>& shapes, const std::vector<int>& reach,
                      const std::vector<char>& swept, const std::vector<std::size_t>& order, int width, int max_size) {
  ColumnOccupancy page(width, max_size);
  PageAttempt attempt;
  attempt.width = width;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    if (swept[i]) continue;
    int x = 0, y = 0;
    if (!find_lowest(page, shapes[i], reach[i], x, y)) continue;
    page.occupy(shapes[i], x, y);
    attempt.placed.push_back(k);
    attempt.where.push_back({0, x, y});
  }
  // Sweeps, one per rectangle size, in the order's order.
  std::vector<char> done(order.size(), 0);
  for (std::size_t first = 0; first < order.size(); ++first) {
    if (!swept[order[first]] || done[first]) continue;
    const int w = shapes[order[first]].width, h = shapes[order[first]].height;
    std::vector<std::size_t> group;
    for (std::size_t k = first; k < order.size(); ++k)
      if (swept[order[k]] && !done[k] && shapes[order[k]].width == w && shapes[order[k]].height == h) {
        group.push_back(k);
        done[k] = 1;
      }
    std::size_t next = 0;
    for (int y = 0; y + h <= max_size && next < group.size(); ++y)
      for (int x = 0; x + w <= width && next < group.size();) {
        int skip = 0;
        if (!page.rectangle_fits(x, y, w, h, skip)) {
          x += skip;
          continue;
        }
        page.occupy(shapes[order[group[next]]], x, y);
        attempt.placed.push_back(group[next]);
        attempt.where.push_back({0, x, y});
        ++next;
        x += w;
      }
  }
  attempt.height = std::max(1, page.used_height());
  return attempt;
}

void check_shape(const ColumnProfile& s, std::size_t i, int max_size) {
  const std::string name = "chart " + std::to_string(i) + " of " + std::to_string(s.width) + "x" + std::to_string(s.height) + " texels";
  if (s.width < 1 || s.height < 1 || s.width > max_size || s.height > max_size)
    throw std::invalid_argument(name + " does not fit a page of at most " + std::to_string(max_size));
  if (s.top.size() != static_cast<std::size_t>(s.width) || s.bottom.size() != static_cast<std::size_t>(s.width))
    throw std::invalid_argument(name + " has column spans for " + std::to_string(s.top.size()) + " columns");
  bool any = false;
  for (std::size_t c = 0; c < s.top.size(); ++c) {
    if (s.top[c] < 0 || s.bottom[c] > s.height)
      throw std::invalid_argument(name + ": column " + std::to_string(c) + " spans rows " + std::to_string(s.top[c]) +
                                  " to " + std::to_string(s.bottom[c]) + ", outside its rectangle");
    any = any || s.top[c] < s.bottom[c];
  }
  if (!any) throw std::invalid_argument(name + " has no texel");
}

}  // namespace

PackedAtlas pack_profiles(const std::vector<ColumnProfile>& shapes, int max_size) {
  PackedAtlas atlas;
  atlas.placements.resize(shapes.size());
  std::vector<int> reach(shapes.size());
  std::map<std::pair<int, int>, std::size_t> rectangles_of_size;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    check_shape(shapes[i], i, max_size);
    reach[i] = reach_of(shapes[i]);
    atlas.used_texels += shapes[i].texels();
    if (is_full_rectangle(shapes[i])) ++rectangles_of_size[{shapes[i].width, shapes[i].height}];
  }
  std::vector<char> swept(shapes.size(), 0);
  for (std::size_t i = 0; i < shapes.size(); ++i)
    swept[i] = is_full_rectangle(shapes[i]) && rectangles_of_size[{shapes[i].width, shapes[i].height}] >= kSweepCount;
  std::vector<std::size_t> order(shapes.size());
  std::iota(order.begin(), order.end(), 0);
  // Tallest first, then widest; the index breaks ties so the result never depends on sort stability.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (shapes[a].height != shapes[b].height) return shapes[a].height > shapes[b].height;
    if (shapes[a].width != shapes[b].width) return shapes[a].width > shapes[b].width;
    return a < b;
  });

  while (!order.empty()) {
    std::uint64_t area = 0;
    int widest = 1;
    for (auto i : order) {
      area += shapes[i].texels();
      widest = std::max(widest, shapes[i].width);
    }
    // Start from a square that would hold everything at 90% fill and widen until it all fits
    // within twice the width; what does not fit a full-size page goes on to the next page.
    int width = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(area) / 0.9))), widest, max_size);
    PageAttempt attempt;
    for (;;) {
      attempt = pack_page(shapes, reach, swept, order, width, max_size);
      const bool all_fit = attempt.placed.size() == order.size();
      if ((all_fit && attempt.height <= width * 2) || width == max_size) break;
      width = std::min(max_size, static_cast<int>(std::ceil(width * 1.08)));
    }
    // Irregular shapes fill some widths much better than others: when the page came out loose,
    // other widths around the estimate are tried and the fullest page kept.
    const auto fill_of = [&](const PageAttempt& a) {
      std::uint64_t used = 0;
      for (auto k : a.placed) used += shapes[order[k]].texels();
      return static_cast<double>(used) / (static_cast<double>(a.width) * a.height);
    };
    if (attempt.placed.size() == order.size() && fill_of(attempt) < kLooseFill) {
      const int first_width = attempt.width;
      double best_fill = fill_of(attempt);
      for (const double factor : kWidthFactors) {
        const int other = std::clamp(static_cast<int>(std::lround(first_width * factor)), widest, max_size);
        if (other == first_width) continue;
        PageAttempt trial = pack_page(shapes, reach, swept, order, other, max_size);
        if (trial.placed.size() != order.size() || trial.height > other * 2) continue;
        const double trial_fill = fill_of(trial);
        if (trial_fill > best_fill) {
          best_fill = trial_fill;
          attempt = std::move(trial);
        }
      }
    }
    if (attempt.placed.empty())
      throw std::logic_error("atlas packer placed nothing on an empty page");  // unreachable: sizes are checked
    const int page = static_cast<int>(atlas.pages.size());
    std::vector<char> taken(order.size(), 0);
    for (std::size_t k = 0; k < attempt.placed.size(); ++k) {
      Placement p = attempt.where[k];
      p.page = page;
      atlas.placements[order[attempt.placed[k]]] = p;
      taken[attempt.placed[k]] = 1;
    }
    atlas.pages.push_back({attempt.width, attempt.height});
    atlas.page_texels += static_cast<std::uint64_t>(attempt.width) * attempt.height;
    std::vector<std::size_t> rest;
    for (std::size_t k = 0; k < order.size(); ++k)
      if (!taken[k]) rest.push_back(order[k]);
    order = std::move(rest);
  }
  return atlas;
}

PackedAtlas pack_rectangles(const std::vector<RectSize>& rects, int max_size) {
  std::vector<ColumnProfile> shapes;
  shapes.reserve(rects.size());
  for (const RectSize& r : rects) shapes.push_back(ColumnProfile::rectangle(r.width, r.height));
  return pack_profiles(shapes, max_size);
}

}  // namespace utx::nodes
