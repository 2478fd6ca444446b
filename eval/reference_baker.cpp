#include "eval/reference_baker.h"

#include <algorithm>
#include <iomanip>

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/atomic_file.h"
#include "scene/image_write.h"

namespace utx::eval {

namespace fs = std::filesystem;

void bake_reference(const scene::TriangleMesh& mesh, const SurfaceColour& colour, const std::string& id,
                    const fs::path& dir, const ReferenceBakeOptions& options) {
  const int k = std::max(2, options.texels_per_face);
  const int cells_per_row = options.page_size / k;
  const std::size_t cells_per_page = static_cast<std::size_t>(cells_per_row) * cells_per_row;
  const std::size_t pages = (mesh.num_faces() + cells_per_page - 1) / cells_per_page;
  const int size = options.page_size;
  fs::create_directories(dir);

  for (std::size_t page = 0; page < pages; ++page) {
    std::vector<float> pixels(static_cast<std::size_t>(size) * size * 3, 0.0f);
    const std::size_t first = page * cells_per_page, last = std::min(mesh.num_faces(), first + cells_per_page);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t f = range.begin(); f != range.end(); ++f) {
        const std::size_t cell = f - first;
        const int x0 = static_cast<int>(cell % cells_per_row) * k, y0 = static_cast<int>(cell / cells_per_row) * k;
        const auto& face = mesh.faces[f];
        const Eigen::Vector3d p0 = mesh.vertices[face[0]].cast<double>(), p1 = mesh.vertices[face[1]].cast<double>(),
                              p2 = mesh.vertices[face[2]].cast<double>();
        for (int b = 0; b < k; ++b) {
          for (int a = 0; a < k; ++a) {
            // Texels beyond the diagonal take the colour of the nearest edge point, so bilinear
            // lookups along the diagonal never mix in another face.
            double s = a / double(k - 1), t = b / double(k - 1);
            if (s + t > 1) {
              const double excess = 0.5 * (s + t - 1);
              s -= excess, t -= excess;
            }
            const Eigen::Vector3f c = colour(f, (1 - s - t) * p0 + s * p1 + t * p2);
            // Row 0 of the image is the top; the cell's t axis runs upwards (OBJ's v up).
            const std::size_t row = static_cast<std::size_t>(size - 1 - (y0 + b));
            for (int ch = 0; ch < 3; ++ch) pixels[(row * size + x0 + a) * 3 + ch] = c[ch];
          }
        }
      }
    });
    scene::write_image(dir / (id + "_page" + std::to_string(page) + ".png"), size, size, 3, pixels, scene::Encoding::Srgb8);
  }

  core::write_file_atomically(dir / (id + ".mtl"), [&](std::ostream& out) {
    for (std::size_t page = 0; page < pages; ++page)
      out << "newmtl page" << page << "\nKd 1 1 1\nmap_Kd " << id << "_page" << page << ".png\n";
  });
  core::write_file_atomically(dir / (id + ".obj"), [&](std::ostream& out) {
    out << "mtllib " << id << ".mtl\n" << std::setprecision(9);
    for (const auto& v : mesh.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const std::size_t cell = f % cells_per_page;
      const double x0 = static_cast<double>(cell % cells_per_row) * k, y0 = static_cast<double>(cell / cells_per_row) * k;
      // Corners at texel centres: (x + 0.5) / size, v measured from the bottom.
      const double u0 = (x0 + 0.5) / size, u1 = (x0 + k - 0.5) / size;
      const double v0 = (y0 + 0.5) / size, v1 = (y0 + k - 0.5) / size;
      out << "vt " << u0 << ' ' << v0 << "\nvt " << u1 << ' ' << v0 << "\nvt " << u0 << ' ' << v1 << '\n';
    }
    std::size_t current_page = SIZE_MAX;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      if (f / cells_per_page != current_page) {
        current_page = f / cells_per_page;
        out << "usemtl page" << current_page << '\n';
      }
      const auto& face = mesh.faces[f];
      out << "f";
      for (int c = 0; c < 3; ++c) out << ' ' << face[c] + 1 << '/' << 3 * f + c + 1;
      out << '\n';
    }
  });
  if (!options.face_view.empty()) {
    const nlohmann::json sidecar = {{"tile", id},
                                    {"views", options.view_names},
                                    {"face_view", options.face_view},
                                    {"filled_faces", options.filled_faces},
                                    {"stats", {{"baker", "reference"}}}};
    core::write_file_atomically(dir / (id + ".faces.json"), [&](std::ostream& out) { out << sidecar.dump() << '\n'; });
  }
}

}  // namespace utx::eval
