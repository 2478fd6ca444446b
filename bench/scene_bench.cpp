// Scene-layer throughput and memory, printed as a table (see docs/scene-format.md for results):
//  1. loading a binary PLY of N faces (generated here): seconds and bytes of RSS per face;
//  2. reading random 64x64 windows from large JPEGs (generated once into a temp folder) through
//     the ImageStore with a memory cap: seconds per window and peak RSS against the cap.
//
//   scene_bench [--faces 2000000] [--photos 100] [--width 4000] [--height 3000] [--windows 200]
//               [--cache-mib 256] [--strip-rows 64] [--only ply|images]

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>

#include "scene/image_store.h"
#include "scene/image_write.h"
#include "scene/mesh.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Resident set size now and its peak since the last reset, from /proc (kB -> bytes).
std::size_t proc_status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::stoull(line.substr(key.size() + 1)) * 1024;
  return 0;
}
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double mib(std::size_t bytes) { return bytes / (1024.0 * 1024.0); }
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A wavy height field of n_faces triangles on a square grid.
utx::scene::TriangleMesh make_grid_mesh(std::size_t n_faces) {
  const auto side = static_cast<std::uint32_t>(std::ceil(std::sqrt(n_faces / 2.0)));
  utx::scene::TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(side + 1) * (side + 1));
  for (std::uint32_t y = 0; y <= side; ++y)
    for (std::uint32_t x = 0; x <= side; ++x)
      mesh.vertices.emplace_back(0.25f * x, 0.25f * y, std::sin(0.01f * x) * std::cos(0.013f * y));
  for (std::uint32_t y = 0; y < side; ++y)
    for (std::uint32_t x = 0; x < side; ++x) {
      const std::uint32_t a = y * (side + 1) + x;
      mesh.faces.push_back({a, a + 1, a + side + 2});
      mesh.faces.push_back({a, a + side + 2, a + side + 1});
    }
  mesh.faces.resize(std::min(mesh.faces.size(), n_faces));
  return mesh;
}

void bench_ply(std::size_t faces) {
  const fs::path path = fs::temp_directory_path() / "utexgen_scene_bench.ply";
  {
    const utx::scene::TriangleMesh mesh = make_grid_mesh(faces);
    utx::scene::save_ply(mesh, path);
  }
  reset_peak_rss();
  const std::size_t rss_before = proc_status_bytes("VmRSS");
  const auto start = Clock::now();
  utx::scene::MeshReport report;
  const utx::scene::TriangleMesh mesh = utx::scene::load_mesh(path, &report);
  const double secs = seconds_since(start);
  const std::size_t peak = proc_status_bytes("VmHWM");
  const std::size_t resident = proc_status_bytes("VmRSS");
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "PLY load: " << mesh.num_faces() << " faces, " << mesh.num_vertices() << " vertices, file "
            << mib(fs::file_size(path)) << " MiB\n";
  std::cout << "  time              " << secs << " s  (" << 1e9 * secs / mesh.num_faces() << " ns/face)\n";
  std::cout << "  peak RSS growth   " << mib(peak - rss_before) << " MiB  (" << double(peak - rss_before) / mesh.num_faces()
            << " B/face)\n";
  std::cout << "  kept RSS growth   " << mib(resident - rss_before) << " MiB  ("
            << double(resident - rss_before) / mesh.num_faces() << " B/face)\n";
  fs::remove(path);
}

fs::path make_photos(int count, int width, int height) {
  const fs::path dir = fs::temp_directory_path() /
                       ("utexgen_scene_bench_jpegs_" + std::to_string(width) + "x" + std::to_string(height));
  fs::create_directories(dir);
  std::vector<float> pixels;
  for (int i = 0; i < count; ++i) {
    const fs::path p = dir / ("photo_" + std::to_string(i) + ".jpg");
    if (fs::exists(p)) continue;
    if (pixels.empty()) pixels.resize(static_cast<std::size_t>(width) * height * 3);
    std::mt19937 rng(i);
    std::uniform_real_distribution<float> noise(0.0f, 0.2f);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        float* px = &pixels[(static_cast<std::size_t>(y) * width + x) * 3];
        px[0] = 0.4f + 0.3f * std::sin(0.01f * x + i) + noise(rng);
        px[1] = 0.4f + 0.3f * std::cos(0.007f * y) + noise(rng);
        px[2] = 0.3f + noise(rng);
      }
    utx::scene::write_image(p, width, height, 3, pixels, utx::scene::Encoding::Srgb8);
  }
  return dir;
}

void bench_images(int photos, int width, int height, int windows, std::size_t cache_mib, int strip_rows) {
  const auto gen_start = Clock::now();
  const fs::path dir = make_photos(photos, width, height);
  std::cout << "JPEG windows: " << photos << " photos " << width << "x" << height << " in " << dir.string() << " (ready after "
            << seconds_since(gen_start) << " s)\n";
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> pick(0, photos - 1), px(0, width - 64), py(0, height - 64);
  reset_peak_rss();
  const std::size_t rss_before = proc_status_bytes("VmRSS");
  utx::scene::ImageStore::Options options;
  options.cache_mib = cache_mib;
  options.strip_rows = strip_rows;
  utx::scene::ImageStore store(options);
  double checksum = 0;
  const auto start = Clock::now();
  for (int i = 0; i < windows; ++i) {
    const int x = px(rng), y = py(rng);
    const utx::scene::ImageRegion r = store.read_rgb(dir / ("photo_" + std::to_string(pick(rng)) + ".jpg"), {x, y, x + 64, y + 64});
    checksum += r.rgb(x + 10, y + 10).sum();
  }
  const double secs = seconds_since(start);
  const std::size_t peak = proc_status_bytes("VmHWM");
  std::cout << "  cap " << cache_mib << " MiB, strip rows " << strip_rows << ", " << windows << " windows of 64x64\n";
  std::cout << "  time              " << secs << " s  (" << 1e3 * secs / windows << " ms/window)\n";
  std::cout << "  cache peak        " << mib(store.peak_cache_bytes()) << " MiB\n";
  std::cout << "  process peak RSS  " << mib(peak) << " MiB  (growth during reads " << mib(peak - rss_before) << " MiB)\n";
  std::cout << "  checksum          " << checksum << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t faces = 2000000, cache_mib = 256;
  int photos = 100, width = 4000, height = 3000, windows = 200, strip_rows = 64;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--faces") faces = std::stoull(value);
    else if (key == "--photos") photos = std::stoi(value);
    else if (key == "--width") width = std::stoi(value);
    else if (key == "--height") height = std::stoi(value);
    else if (key == "--windows") windows = std::stoi(value);
    else if (key == "--cache-mib") cache_mib = std::stoull(value);
    else if (key == "--strip-rows") strip_rows = std::stoi(value);
    else if (key == "--only") only = value;
    else {
      std::cerr << "unknown option " << key << '\n';
      return 2;
    }
  }
  if (only.empty() || only == "ply") bench_ply(faces);
  if (only.empty() || only == "images") bench_images(photos, width, height, windows, cache_mib, strip_rows);
  return 0;
}
