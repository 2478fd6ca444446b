#include "nodes/tileset/build_tileset.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "nodes/tileset/level0_pages.h"
#include "nodes/tileset/lod_mesh.h"
#include "nodes/tileset/page_resample.h"
#include "nodes/tileset/rebake_level.h"
#include "nodes/tileset/simplify.h"
#include "nodes/tileset/stale_contents.h"
#include "scene/mesh.h"

namespace utx::nodes::tileset {
namespace {

// Bump when the contents written for the same inputs change.
constexpr int kBuildVersion = 4;
constexpr const char* kBuildRecord = "build.json";
// A coarser level that keeps more than this share of the finer one's faces gains too little to
// be worth a level (its locked borders dominate).
constexpr double kMinReduction = 0.75;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::uint64_t file_hash(const std::filesystem::path& path, std::uint64_t* bytes = nullptr) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  core::Fnv1a64 h;
  std::string buffer(1 << 20, '\0');
  std::uint64_t total = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    h.add(std::string_view(buffer.data(), n));
    total += n;
  }
  if (bytes != nullptr) *bytes = total;
  return h.value();
}

// Bounds in the tileset's frame (the scene's as the user gave it, z up) of glTF-frame (y up)
// positions moved by their node translation.
scene::Box3 scene_bounds(const LodMesh& mesh) {
  scene::Box3 box;
  for (const auto& p : mesh.primitives)
    for (const auto& v : p.positions) {
      const Eigen::Vector3d g = v.cast<double>() + mesh.translation;
      box.extend(Eigen::Vector3d(g.x(), -g.z(), g.y()));
    }
  return box;
}

// One content of the tileset, as build.json records it.
struct Content {
  std::string uri;  // relative to tileset.json
  std::uint64_t key = 0;   // what it was built from
  std::uint64_t hash = 0;  // of the file
  std::uint64_t bytes = 0;
  scene::Box3 box;         // of the content itself
  double geometric_error = 0;
  double simplification_error = 0;  // accumulated from level 0, metres
  std::size_t faces = 0;

  nlohmann::json to_json() const {
    return {{"uri", uri},
            {"key", core::to_hex(key)},
            {"hash", core::to_hex(hash)},
            {"bytes", bytes},
            {"box", {box.min.x(), box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z()}},
            {"geometric_error", geometric_error},
            {"simplification_error", simplification_error},
            {"faces", faces}};
  }
  static std::optional<Content> from_json(const nlohmann::json& j) {
    try {
      Content c;
      c.uri = j.at("uri").get<std::string>();
      c.key = std::stoull(j.at("key").get<std::string>(), nullptr, 16);
      c.hash = std::stoull(j.at("hash").get<std::string>(), nullptr, 16);
      c.bytes = j.at("bytes").get<std::uint64_t>();
      const auto& b = j.at("box");
      c.box.min = Eigen::Vector3d(b.at(0), b.at(1), b.at(2));
      c.box.max = Eigen::Vector3d(b.at(3), b.at(4), b.at(5));
      c.geometric_error = j.at("geometric_error").get<double>();
      c.simplification_error = j.at("simplification_error").get<double>();
      c.faces = j.at("faces").get<std::size_t>();
      return c;
    } catch (const std::exception&) {
      return std::nullopt;  // an unreadable record entry is rebuilt, never trusted
    }
  }
};

// A node of the tree: one content, its children's nodes below it.
struct TreeNode {
  Content content;
  std::filesystem::path file;
  scene::Box3 box;  // content and every descendant
  std::vector<TreeNode> children;
};

struct BuildRecord {
  std::uint64_t options_key = 0;
  std::map<std::string, std::vector<Content>> chains;  // tile id -> levels 0 (finest) .. n
  std::map<std::string, Content> merged;               // uri -> merged content
};

class Builder {
 public:
  Builder(const TilesetInput& input, const TilesetOptions& options, const graph::Interrupter& interrupter)
      : input_(input), options_(options), interrupter_(interrupter) {
    core::Fnv1a64 h;
    h.field(std::to_string(kBuildVersion)).field(options.coarse_atlas == CoarseAtlas::rebake ? "rebake" : "halve");
    h.field(number_text(options.keep)).field(std::to_string(options.min_faces));
    h.field(std::to_string(options.min_page_side)).field(std::to_string(options.jpeg_quality));
    h.field(options.geometry == GeometryCoding::quantized ? "quantized" : "floats").field(number_text(options.position_step));
    h.field(options.jpeg_chroma == JpegChroma::full ? "chroma 4:4:4" : "chroma 4:2:0").field(options.unlit ? "unlit" : "normals");
    options_key_ = h.value();
    encoding_.geometry = options.geometry;
    encoding_.position_step = options.position_step;
    encoding_.normals = !options.unlit;
    read_record();
  }

  TilesetResult run() {
    TilesetResult result;
    result.tiles = input_.tiles.size();
    std::vector<TreeNode> chains(input_.tiles.size());
    std::size_t finished = 0;
    tbb::parallel_for(std::size_t{0}, input_.tiles.size(), [&](std::size_t i) {
      interrupter_.check_cancelled();
      chains[i] = tile_chain(input_.tiles[i]);
      // Counted under the lock so that the fractions reported never decrease.
      std::lock_guard lock(progress_mutex_);
      const std::size_t n = ++finished;
      interrupter_.progress(0.8 * static_cast<double>(n) / static_cast<double>(input_.tiles.size()),
                            "tile " + input_.tiles[i].id);
    });
    TreeNode root = quadtree(std::move(chains), "r");
    interrupter_.progress(0.95, "tileset.json");
    write_tileset_json(root);
    write_record();
    // Only now: until the new tileset.json is in place, the old one may still reference them.
    std::set<std::string> referenced;
    collect_uris(root, referenced);
    result.removed = remove_stale_contents(input_.out_dir, referenced);
    count(root, 0, result);
    result.tileset_json = input_.out_dir / "tileset.json";
    result.root_bytes = root.content.bytes;
    result.built = built_.load();
    result.source_bytes = source_bytes_.load();
    result.reused = reused_.load();
    return result;
  }

 private:
  // Whether a recorded content may be reused: built from the same key, and its file unchanged.
  bool verified(const Content& recorded, std::uint64_t key) const {
    if (recorded.key != key) return false;
    std::error_code ec;
    const auto path = input_.out_dir / recorded.uri;
    if (std::filesystem::file_size(path, ec) != recorded.bytes || ec) return false;
    try {
      return file_hash(path) == recorded.hash;
    } catch (const std::exception&) {
      return false;
    }
  }

  std::uint64_t derived_key(std::uint64_t from, const std::string& what) const {
    core::Fnv1a64 h;
    h.field(core::to_hex(options_key_)).field(core::to_hex(from)).field(what);
    return h.value();
  }

  Content write_content(const LodMesh& mesh, const std::string& uri, std::uint64_t key) {
    Content c;
    c.uri = uri;
    c.key = key;
    const auto path = input_.out_dir / uri;
    std::filesystem::create_directories(path.parent_path());
    write_lod_glb(mesh, path, encoding_);
    c.hash = file_hash(path, &c.bytes);
    c.box = scene_bounds(mesh);
    if (encoding_.geometry == GeometryCoding::quantized) {
      // The file's positions lie on the grid, within half a step of the mesh's.
      const Eigen::Vector3d half_step = Eigen::Vector3d::Constant(0.5 * position_grid_step(encoding_.position_step));
      c.box.min -= half_step;
      c.box.max += half_step;
    }
    c.faces = mesh.faces();
    ++built_;
    return c;
  }

  // The next coarser level: rebaked, or simplified with its pages halved; nullopt when it keeps
  // more than `max_kept` of the faces.
  std::optional<SimplifyResult> coarser(const LodMesh& mesh, double max_kept) const {
    if (options_.coarse_atlas == CoarseAtlas::rebake) {
      RebakeOptions rebake;
      rebake.keep = options_.keep;
      rebake.jpeg_quality = options_.jpeg_quality;
      rebake.jpeg_chroma = options_.jpeg_chroma;
      rebake.max_kept = max_kept;
      return rebake_coarser_level(mesh, rebake);
    }
    SimplifyResult r = simplify_level(mesh, options_.keep);
    if (static_cast<double>(r.mesh.faces()) > max_kept * static_cast<double>(mesh.faces())) return std::nullopt;
    tbb::parallel_for(std::size_t{0}, r.mesh.pages.size(), [&](std::size_t i) {
      const DecodedPage* decoded = i < mesh.halved_pages.size() && !mesh.halved_pages[i].srgb8.empty() ? &mesh.halved_pages[i] : nullptr;
      const PageSize size = page_size(r.mesh.pages[i]);
      // Level 0's pages were decoded and halved already: those pixels, unless min_page_side holds the page larger.
      if (decoded != nullptr && decoded->width == std::min(size.width, std::max(options_.min_page_side, (size.width + 1) / 2)) &&
          decoded->height == std::min(size.height, std::max(options_.min_page_side, (size.height + 1) / 2)))
        r.mesh.pages[i] = encode_page(decoded->srgb8, decoded->width, decoded->height, options_.jpeg_quality, options_.jpeg_chroma);
      else
        r.mesh.pages[i] = halve_page(r.mesh.pages[i], options_.min_page_side, options_.jpeg_quality, options_.jpeg_chroma);
    });
    return r;
  }

  TreeNode tile_chain(const TilesetTile& tile) {
    std::uint64_t source_bytes = 0;
    const std::uint64_t source_key = file_hash(tile.glb, &source_bytes);
    source_bytes_ += source_bytes;
    const std::uint64_t key0 = derived_key(source_key, "level0");
    std::vector<Content> levels;
    if (auto it = record_.chains.find(tile.id); it != record_.chains.end() && record_.options_key == options_key_ &&
                                                 !it->second.empty() && it->second[0].uri == level0_uri(tile)) {
      bool all = verified(it->second[0], key0);
      for (std::size_t k = 1; k < it->second.size() && all; ++k)
        all = verified(it->second[k], derived_key(it->second[k - 1].key, "level"));
      if (all) {
        levels = it->second;
        reused_ += levels.size();
      }
    }
    if (levels.empty()) levels = build_chain(tile, key0);
    {
      std::lock_guard lock(record_mutex_);
      new_record_.chains[tile.id] = levels;
    }
    // Coarsest first: each level's node holds the next finer one.
    TreeNode node;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      TreeNode up;
      up.content = levels[k];
      up.box = levels[0].box;
      if (k > 0) up.children.push_back(std::move(node));
      node = std::move(up);
    }
    return node;
  }

  static std::string level0_uri(const TilesetTile& tile) { return "tiles/" + tile.id + "/L0.glb"; }

  std::vector<Content> build_chain(const TilesetTile& tile, std::uint64_t key0) {
    LodMesh level = read_lod_glb(tile.glb);
    encode_level0_pages(level, options_.jpeg_quality, options_.jpeg_chroma,
                        level.faces() > static_cast<std::size_t>(options_.min_faces));
    std::vector<Content> levels{write_content(level, level0_uri(tile), key0)};
    while (level.faces() > static_cast<std::size_t>(options_.min_faces)) {
      interrupter_.check_cancelled();
      std::optional<SimplifyResult> step = coarser(level, kMinReduction);
      if (!step) break;
      SimplifyResult& r = *step;
      const Content& finer = levels.back();
      const std::string uri = "tiles/" + tile.id + "/L" + std::to_string(levels.size()) + ".glb";
      Content c = write_content(r.mesh, uri, derived_key(finer.key, "level"));
      c.simplification_error = finer.simplification_error + r.error;
      c.geometric_error = std::max({c.simplification_error, texel_footprint(r.mesh), finer.geometric_error});
      levels.push_back(c);
      level = std::move(r.mesh);
    }
    return levels;
  }

  // Tiles grouped by the quadrants of their centres, recursively; one node merges its children.
  TreeNode quadtree(std::vector<TreeNode> nodes, const std::string& name) {
    if (nodes.size() == 1) return std::move(nodes[0]);
    std::vector<std::vector<TreeNode>> quadrants(4);
    // Centres, not boxes, decide: overlapping tiles still land in one quadrant each.
    std::vector<Eigen::Vector3d> centres;
    for (const auto& n : nodes) centres.push_back(0.5 * (n.box.min + n.box.max));
    Eigen::Vector3d lo = centres[0], hi = centres[0];
    for (const auto& c : centres) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    const Eigen::Vector3d split = 0.5 * (lo + hi);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const int q = (centres[i].x() > split.x() ? 1 : 0) + (centres[i].y() > split.y() ? 2 : 0);
      quadrants[static_cast<std::size_t>(q)].push_back(std::move(nodes[i]));
    }
    std::vector<std::pair<int, std::vector<TreeNode>>> groups;
    for (int q = 0; q < 4; ++q)
      if (!quadrants[static_cast<std::size_t>(q)].empty()) groups.emplace_back(q, std::move(quadrants[static_cast<std::size_t>(q)]));
    if (groups.size() == 1) {
      // Every centre on one side: the centres coincide. Merge them directly.
      TreeNode merged_parent;
      merged_parent.children = std::move(groups[0].second);
      return merge(std::move(merged_parent), name);
    }
    TreeNode parent;
    parent.children.resize(groups.size());
    tbb::task_group tasks;
    for (std::size_t g = 0; g < groups.size(); ++g)
      tasks.run([&, g] { parent.children[g] = quadtree(std::move(groups[g].second), name + std::to_string(groups[g].first)); });
    tasks.wait();
    return merge(std::move(parent), name);
  }

  // The content of a node above the tiles: its children's contents together, one level coarser.
  TreeNode merge(TreeNode parent, const std::string& name) {
    interrupter_.check_cancelled();
    core::Fnv1a64 h;
    h.field(core::to_hex(options_key_)).field("merge");
    for (const auto& child : parent.children) {
      h.field(core::to_hex(child.content.key));
      parent.box.extend(child.box);
    }
    const std::uint64_t key = h.value();
    const std::string uri = "merged/" + name + ".glb";
    const auto recorded = record_.merged.find(uri);
    if (record_.options_key == options_key_ && recorded != record_.merged.end() && verified(recorded->second, key)) {
      parent.content = recorded->second;
      ++reused_;
    } else {
      LodMesh together;
      double child_simplification = 0, child_error = 0;
      for (const auto& child : parent.children) {
        LodMesh part = read_lod_glb(input_.out_dir / child.content.uri);
        // All tiles of a run share the scene's local origin.
        if (&child == &parent.children.front()) together.translation = part.translation;
        else if (part.translation != together.translation)
          throw std::runtime_error(child.content.uri + ": its translation differs from its neighbours' (tiles of other runs?)");
        const int offset = static_cast<int>(together.pages.size());
        for (auto& page : part.pages) together.pages.push_back(std::move(page));
        for (auto& p : part.primitives) {
          if (p.page >= 0) p.page += offset;
          together.primitives.push_back(std::move(p));
        }
        child_simplification = std::max(child_simplification, child.content.simplification_error);
        child_error = std::max(child_error, child.content.geometric_error);
      }
      // A node above the tiles needs a content, however little it reduces its children.
      SimplifyResult r = coarser(together, 1.0).value();
      Content c = write_content(r.mesh, uri, key);
      c.simplification_error = child_simplification + r.error;
      c.geometric_error = std::max({c.simplification_error, texel_footprint(r.mesh), child_error});
      parent.content = c;
    }
    std::lock_guard lock(record_mutex_);
    new_record_.merged[uri] = parent.content;
    return parent;
  }

  nlohmann::json node_json(const TreeNode& node) const {
    const Eigen::Vector3d centre = 0.5 * (node.box.min + node.box.max);
    // A flat level still needs a box with volume for readers that test containment.
    const Eigen::Vector3d half = (0.5 * (node.box.max - node.box.min)).cwiseMax(Eigen::Vector3d::Constant(1e-3));
    nlohmann::json j = {
        {"boundingVolume",
         {{"box", {centre.x(), centre.y(), centre.z(), half.x(), 0, 0, 0, half.y(), 0, 0, 0, half.z()}}}},
        {"geometricError", node.content.geometric_error},
        {"refine", "REPLACE"},
        {"content", {{"uri", node.content.uri}}}};
    if (!node.children.empty()) {
      j["children"] = nlohmann::json::array();
      for (const auto& child : node.children) j["children"].push_back(node_json(child));
    }
    return j;
  }

  void write_tileset_json(const TreeNode& root) const {
    nlohmann::json root_json = node_json(root);
    if (input_.root_transform) {
      nlohmann::json m = nlohmann::json::array();
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m.push_back((*input_.root_transform)(r, c));  // column-major
      root_json["transform"] = m;
    }
    const double top_error = root.content.geometric_error > 0 ? 2.0 * root.content.geometric_error : 1.0;
    const nlohmann::json tileset = {{"asset", {{"version", "1.1"}, {"generator", "utexgen"}}},
                                    {"geometricError", top_error},
                                    {"root", root_json}};
    core::write_file_atomically(input_.out_dir / "tileset.json", [&](std::ostream& out) { out << tileset.dump(1) << "\n"; });
  }

  void read_record() {
    std::ifstream in(input_.out_dir / kBuildRecord);
    if (!in) return;
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      record_.options_key = std::stoull(j.at("options_key").get<std::string>(), nullptr, 16);
      for (const auto& [id, levels] : j.at("chains").items()) {
        std::vector<Content> chain;
        for (const auto& level : levels) {
          auto c = Content::from_json(level);
          if (!c) {
            chain.clear();
            break;
          }
          chain.push_back(*c);
        }
        if (!chain.empty()) record_.chains[id] = chain;
      }
      for (const auto& entry : j.at("merged"))
        if (auto c = Content::from_json(entry)) record_.merged[c->uri] = *c;
    } catch (const std::exception&) {
      record_ = {};  // a damaged record only costs a rebuild
    }
  }

  void write_record() const {
    nlohmann::json j = {{"version", kBuildVersion}, {"options_key", core::to_hex(options_key_)}};
    j["chains"] = nlohmann::json::object();
    for (const auto& [id, levels] : new_record_.chains) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& c : levels) list.push_back(c.to_json());
      j["chains"][id] = list;
    }
    j["merged"] = nlohmann::json::array();
    for (const auto& [uri, c] : new_record_.merged) j["merged"].push_back(c.to_json());
    core::write_file_atomically(input_.out_dir / kBuildRecord, [&](std::ostream& out) { out << j.dump(1) << "\n"; });
  }

  static void collect_uris(const TreeNode& node, std::set<std::string>& uris) {
    uris.insert(node.content.uri);
    for (const auto& child : node.children) collect_uris(child, uris);
  }

  static void count(const TreeNode& node, std::size_t depth, TilesetResult& result) {
    ++result.nodes;
    if (node.children.empty()) {
      result.depth = std::max(result.depth, depth + 1);
      result.level0_faces += node.content.faces;
      result.level0_bytes += node.content.bytes;
    } else {
      result.coarse_bytes += node.content.bytes;
    }
    for (const auto& child : node.children) count(child, depth + 1, result);
  }

  const TilesetInput& input_;
  const TilesetOptions& options_;
  const graph::Interrupter& interrupter_;
  std::uint64_t options_key_ = 0;
  BuildRecord record_;
  BuildRecord new_record_;
  std::mutex record_mutex_, progress_mutex_;
  std::atomic<std::size_t> built_{0}, reused_{0};
  std::atomic<std::uint64_t> source_bytes_{0};
  LodEncoding encoding_;
};

}  // namespace

const graph::ParamTable<TilesetOptions>& tileset_option_params() {
  static const auto table =
      graph::ParamTable<TilesetOptions>()
          .choice("coarse_atlas", &TilesetOptions::coarse_atlas,
                  {{"rebake", CoarseAtlas::rebake}, {"halve", CoarseAtlas::halve}},
                  "coarser levels' texture: an atlas of their own baked from the finer level, so chart seams do not "
                  "hold the simplifier back (rebake), or the finer level's pages halved (halve)")
          .real("keep", &TilesetOptions::keep, 0.05, 0.9, "faces of each coarser level, as a fraction of the finer level's")
          .integer("min_faces", &TilesetOptions::min_faces, 16, 100000000,
                   "a tile's pyramid ends at a level with at most this many faces")
          .integer("min_page_side", &TilesetOptions::min_page_side, 1, 16384,
                   "halve: atlas pages are never halved below this many texels a side")
          .integer("jpeg_quality", &TilesetOptions::jpeg_quality, 0, 100,
                   "every level's atlas pages as JPEG at this quality (level 0: the tiles' PNG pages re-encoded, JPEG "
                   "pages kept as they are); 0: level 0's pages as the tiles have them, coarser levels' as PNG")
          .choice("jpeg_chroma", &TilesetOptions::jpeg_chroma, {{"full", JpegChroma::full}, {"half", JpegChroma::half}},
                  "JPEG pages' colour: at every texel (full, 4:4:4) or at every other texel each way (half, 4:2:0: "
                  "smaller, blurs colour edges)")
          .choice("geometry", &TilesetOptions::geometry,
                  {{"quantized", GeometryCoding::quantized}, {"floats", GeometryCoding::floats}},
                  "vertex data of the contents: quantized (KHR_mesh_quantization: 16-bit positions on a grid shared by "
                  "all tiles, byte normals, 16-bit texture coordinates and indices) or 32-bit floats")
          .boolean("unlit", &TilesetOptions::unlit,
                   "contents without vertex normals and with unlit materials (KHR_materials_unlit): the photos carry "
                   "their own light; false: normals written, materials lit")
          .real("position_step", &TilesetOptions::position_step, 1e-5, 1.0,
                "quantized: the positions' grid step is the largest power of two of metres not above this");
  return table;
}

std::string TilesetOptions::check() const { return tileset_option_params().check(*this); }

TilesetResult build_tileset(const TilesetInput& input, const TilesetOptions& options,
                            const graph::Interrupter& interrupter) {
  if (const std::string problem = options.check(); !problem.empty()) throw std::invalid_argument(problem);
  if (input.tiles.empty()) throw std::runtime_error("no tile has a .glb to build the tileset from");
  std::filesystem::create_directories(input.out_dir);
  Builder builder(input, options, interrupter);
  return builder.run();
}

}  // namespace utx::nodes::tileset
