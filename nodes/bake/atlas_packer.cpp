#include "nodes/bake/atlas_packer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace utx::nodes::bake {
namespace {

// The skyline: the top edge of everything placed so far, as segments sorted by x that cover
// [0, width) without gaps.
class Skyline {
 public:
  Skyline(int width, int height) : width_(width), height_(height) { segments_.push_back({0, 0, width}); }

  // Finds the lowest position (ties: leftmost) for a w x h rectangle; false if none fits.
  bool find(int w, int h, int& best_x, int& best_y, std::size_t& best_segment) const {
    int best_top = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      const int x = segments_[i].x;
      if (x + w > width_) break;
      int y = 0;
      int remaining = w;
      for (std::size_t k = i; remaining > 0; ++k) {
        y = std::max(y, segments_[k].y);
        if (y + h > height_ || y + h >= best_top) break;
        remaining -= segments_[k].width;
      }
      if (remaining > 0) continue;
      best_top = y + h;
      best_x = x;
      best_y = y;
      best_segment = i;
    }
    return best_top != std::numeric_limits<int>::max();
  }

  void place(std::size_t segment, int x, int y, int w, int h) {
    const Segment top{x, y + h, w};
    std::size_t end = segment;
    while (end < segments_.size() && segments_[end].x + segments_[end].width <= x + w) ++end;
    if (end < segments_.size() && segments_[end].x < x + w) {
      // The last covered segment sticks out on the right: keep its uncovered part.
      const int right = segments_[end].x + segments_[end].width;
      segments_[end].x = x + w;
      segments_[end].width = right - (x + w);
    }
    segments_.erase(segments_.begin() + static_cast<std::ptrdiff_t>(segment),
                    segments_.begin() + static_cast<std::ptrdiff_t>(end));
    segments_.insert(segments_.begin() + static_cast<std::ptrdiff_t>(segment), top);
    merge_level_neighbours(segment);
    used_height_ = std::max(used_height_, y + h);
  }

  int used_height() const { return used_height_; }

 private:
  struct Segment {
    int x, y, width;
  };
  void merge_level_neighbours(std::size_t i) {
    if (i + 1 < segments_.size() && segments_[i + 1].y == segments_[i].y) {
      segments_[i].width += segments_[i + 1].width;
      segments_.erase(segments_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    }
    if (i > 0 && segments_[i - 1].y == segments_[i].y) {
      segments_[i - 1].width += segments_[i].width;
      segments_.erase(segments_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }

  int width_, height_;
  int used_height_ = 0;
  std::vector<Segment> segments_;
};

struct PageAttempt {
  std::vector<std::size_t> placed;  // indices into the order given
  std::vector<Placement> where;
  int width = 0, height = 0;
};

PageAttempt pack_page(const std::vector<RectSize>& rects, const std::vector<std::size_t>& order, int width,
                      int max_size) {
  Skyline skyline(width, max_size);
  PageAttempt attempt;
  attempt.width = width;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const RectSize& r = rects[order[k]];
    int x = 0, y = 0;
    std::size_t segment = 0;
    if (!skyline.find(r.width, r.height, x, y, segment)) continue;
    skyline.place(segment, x, y, r.width, r.height);
    attempt.placed.push_back(k);
    attempt.where.push_back({0, x, y});
  }
  attempt.height = skyline.used_height();
  return attempt;
}

}  // namespace

PackedAtlas pack_rectangles(const std::vector<RectSize>& rects, int max_size) {
  PackedAtlas atlas;
  atlas.placements.resize(rects.size());
  std::vector<std::size_t> order(rects.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (rects[i].width < 1 || rects[i].height < 1 || rects[i].width > max_size || rects[i].height > max_size)
      throw std::invalid_argument("chart " + std::to_string(i) + " of " + std::to_string(rects[i].width) + "x" +
                                  std::to_string(rects[i].height) + " texels does not fit a page of at most " +
                                  std::to_string(max_size));
    atlas.used_texels += static_cast<std::uint64_t>(rects[i].width) * rects[i].height;
  }
  // Largest first: tallest, then widest; the index breaks ties so the result never depends on sort stability.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (rects[a].height != rects[b].height) return rects[a].height > rects[b].height;
    if (rects[a].width != rects[b].width) return rects[a].width > rects[b].width;
    return a < b;
  });

  while (!order.empty()) {
    std::uint64_t area = 0;
    int widest = 1;
    for (auto i : order) {
      area += static_cast<std::uint64_t>(rects[i].width) * rects[i].height;
      widest = std::max(widest, rects[i].width);
    }
    // Start from a square that would hold everything at 90% fill and widen until it all fits;
    // what does not fit a full-size page goes on to the next page.
    int width = std::clamp(static_cast<int>(std::ceil(std::sqrt(area / 0.9))), widest, max_size);
    PageAttempt attempt;
    for (;;) {
      attempt = pack_page(rects, order, width, max_size);
      const bool all_fit = attempt.placed.size() == order.size();
      if ((all_fit && attempt.height <= width * 2) || width == max_size) break;
      width = std::min(max_size, static_cast<int>(std::ceil(width * 1.08)));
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

}  // namespace utx::nodes::bake
