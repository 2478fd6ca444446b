#include "nodes/bake/obj_writer.h"

#include <charconv>
#include <string>

#include "core/atomic_file.h"

namespace utx::nodes::bake {
namespace {

class TextBuffer {
 public:
  TextBuffer& operator<<(std::string_view s) {
    text_.append(s);
    return *this;
  }
  TextBuffer& operator<<(char c) {
    text_.push_back(c);
    return *this;
  }
  template <class Number>
  TextBuffer& number(Number value) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
    text_.append(buffer, end);
    return *this;
  }
  void reserve(std::size_t n) { text_.reserve(n); }
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

void save_text(const std::filesystem::path& path, const std::string& text) {
  core::write_file_atomically(path, [&](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

std::string material_name(int page) { return page < 0 ? "untextured" : "page" + std::to_string(page); }

}  // namespace

void write_obj(const TileLayout& layout, const std::filesystem::path& dir) {
  const scene::TriangleMesh& mesh = *layout.mesh;
  const std::string obj_name = layout.tile_id + ".obj";
  const std::string mtl_name = layout.tile_id + ".mtl";

  TextBuffer mtl;
  mtl << "# utexgen textured tile " << layout.tile_id << '\n';
  for (const MaterialGroup& group : layout.groups) {
    mtl << "newmtl " << material_name(group.page) << '\n';
    if (group.page < 0) {
      mtl << "Ka 0 0 0\nKd " << std::to_string(kUntexturedSrgb) << ' ' << std::to_string(kUntexturedSrgb) << ' '
          << std::to_string(kUntexturedSrgb) << "\nKs 0 0 0\nillum 1\n";
    } else {
      mtl << "Ka 0 0 0\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " << layout.page_file(group.page) << '\n';
    }
  }
  save_text(dir / mtl_name, mtl.str());

  TextBuffer obj;
  obj.reserve(mesh.num_vertices() * 40 + mesh.num_faces() * 40);
  obj << "# utexgen textured tile " << layout.tile_id << "\nmtllib " << mtl_name << '\n';
  const bool local_frame_is_users = layout.origin.isZero(0);
  for (const auto& v : mesh.vertices) {
    obj << "v";
    for (int a = 0; a < 3; ++a) {
      obj << ' ';
      if (local_frame_is_users) obj.number(v[a]);
      else obj.number(static_cast<double>(v[a]) + layout.origin[a]);
    }
    obj << '\n';
  }
  // One texture coordinate per chart vertex, charts in order.
  std::vector<std::size_t> first_uv(layout.charts.size() + 1, 0);
  for (std::size_t c = 0; c < layout.charts.size(); ++c) {
    const Chart& chart = layout.charts[c];
    const RectSize& page = layout.pages[static_cast<std::size_t>(chart.page)];
    for (std::uint32_t k = 0; k < chart.vertices.size(); ++k) {
      const Eigen::Vector2d t = layout.page_texel(chart, k);
      obj << "vt ";
      obj.number(static_cast<float>(t.x() / page.width)) << ' ';
      obj.number(static_cast<float>(1.0 - t.y() / page.height)) << '\n';
    }
    first_uv[c + 1] = first_uv[c] + chart.vertices.size();
  }
  for (const MaterialGroup& group : layout.groups) {
    obj << "usemtl " << material_name(group.page) << '\n';
    for (std::uint32_t f : group.faces) {
      const scene::Face& face = mesh.faces[f];
      obj << 'f';
      const std::uint32_t c = layout.face_chart[f];
      for (int corner = 0; corner < 3; ++corner) {
        obj << ' ';
        obj.number(face[corner] + 1ull);
        if (c != kNoChart) {
          obj << '/';
          obj.number(first_uv[c] + layout.charts[c].corners[layout.face_slot[f]][corner] + 1);
        }
      }
      obj << '\n';
    }
  }
  save_text(dir / obj_name, obj.str());
}

}  // namespace utx::nodes::bake
