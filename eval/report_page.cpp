#include "eval/report_page.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/atomic_file.h"
#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::eval {

namespace fs = std::filesystem;

void write_camera_images(const fs::path& dir, const CameraImages& camera) {
  fs::create_directories(dir);
  const ImagePair& p = camera.pair;
  const std::string stem = fs::path(camera.name).stem().string();
  scene::write_image(dir / (stem + "_result.png"), p.width, p.height, 3, gained_result(p, camera.gain), scene::Encoding::Srgb8);
  std::vector<float> reference = p.reference;
  for (float& v : reference) v = std::clamp(v, 0.0f, 1.0f);
  scene::write_image(dir / (stem + "_reference.png"), p.width, p.height, 3, reference, scene::Encoding::Srgb8);
  // The heat map's colours are display values: linearise them so the sRGB encoder restores them.
  std::vector<float> heat = heat_map(p, pixel_errors(p, camera.gain), 0.3f);
  for (float& v : heat) v = scene::srgb_to_linear(v);
  scene::write_image(dir / (stem + "_error.png"), p.width, p.height, 3, heat, scene::Encoding::Srgb8);
}

void write_report(const fs::path& dir, const nlohmann::json& numbers, const std::string& reference_label) {
  fs::create_directories(dir);
  core::write_file_atomically(dir / "eval.json", [&](std::ostream& out) { out << numbers.dump(2) << '\n'; });
  std::ostringstream html;
  html << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>utexgen eval</title>\n"
       << "<style>body{font-family:sans-serif;margin:1em}img{width:32%;margin:0.3%}td,th{padding:2px 8px;text-align:right}"
       << "h3{margin-bottom:0.2em}</style></head><body>\n<h1>utexgen eval</h1>\n<h2>Summary</h2>\n<table>\n";
  for (const auto& [key, value] : numbers.items()) {
    if (value.is_object() || value.is_array()) continue;
    html << "<tr><th>" << key << "</th><td>" << value.dump() << "</td></tr>\n";
  }
  for (const char* group : {"seams", "faces", "unseen"}) {
    if (!numbers.contains(group)) continue;
    for (const auto& [key, value] : numbers[group].items())
      if (!value.is_array()) html << "<tr><th>" << group << '.' << key << "</th><td>" << value.dump() << "</td></tr>\n";
  }
  html << "</table>\n<p>Columns: result (after the gain fit), " << reference_label
       << ", error (black 0, red 0.15, yellow &ge; 0.3; blue: not covered; grey: no reference).</p>\n";
  if (numbers.contains("cameras")) {
    for (const auto& camera : numbers["cameras"]) {
      const std::string stem = fs::path(camera.at("name").get<std::string>()).stem().string();
      html << "<h3>" << stem << " &mdash; PSNR " << std::fixed << std::setprecision(2) << camera.value("psnr", 0.0)
           << " dB, gross " << std::setprecision(3) << 100.0 * camera.value("gross_error_rate", 0.0) << " %</h3>\n"
           << "<img src=\"" << stem << "_result.png\"><img src=\"" << stem << "_reference.png\"><img src=\"" << stem
           << "_error.png\">\n";
    }
  }
  html << "</body></html>\n";
  core::write_file_atomically(dir / "index.html", [&](std::ostream& out) { out << html.str(); });
}

}  // namespace utx::eval
