#include "report/html_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/atomic_file.h"
#include "report/palette.h"

namespace utx::report {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v, int precision = 2) {
  std::ostringstream s;
  if (std::abs(v) >= 1e5 || (v != 0 && std::abs(v) < 1e-3)) s << std::setprecision(3) << v;
  else s << std::fixed << std::setprecision(std::abs(v - std::round(v)) < 1e-9 ? 0 : precision) << v;
  return s.str();
}

std::string css_colour(const Eigen::Vector3f& linear) {
  auto enc = [](float v) { return static_cast<int>(std::round(255.f * std::sqrt(std::clamp(v, 0.f, 1.f)))); };
  std::ostringstream s;
  s << "rgb(" << enc(linear.x()) << "," << enc(linear.y()) << "," << enc(linear.z()) << ")";
  return s.str();
}

// Tile boxes seen from above with their status, and the camera centres.
std::string layout_svg(const RunSummary& run) {
  scene::Box3 all;
  for (const auto& t : run.tiles) all.extend(t.box);
  for (const auto& c : run.camera_centres) all.extend(c);
  if (all.empty()) return "<p>No tiles.</p>";
  const double margin = 0.03 * std::max(all.size().x(), all.size().y());
  const double x0 = all.min.x() - margin, y1 = all.max.y() + margin;
  const double w = all.size().x() + 2 * margin, h = all.size().y() + 2 * margin;
  const double scale = 640.0 / std::max(w, h);
  auto px = [&](double x) { return (x - x0) * scale; };
  auto py = [&](double y) { return (y1 - y) * scale; };
  std::ostringstream s;
  s << "<svg class=\"layout\" width=\"" << number(w * scale) << "\" height=\"" << number(h * scale) << "\">";
  for (const auto& t : run.tiles) {
    const char* fill = t.status == "failed" ? "#f4b6b6" : (t.status == "skipped" ? "#dde6f0" : "#cfe8cf");
    s << "<a href=\"#tile-" << escape(t.id) << "\"><rect x=\"" << number(px(t.box.min.x())) << "\" y=\""
      << number(py(t.box.max.y())) << "\" width=\"" << number(t.box.size().x() * scale) << "\" height=\""
      << number(t.box.size().y() * scale) << "\" fill=\"" << fill
      << "\" fill-opacity=\"0.6\" stroke=\"#333\"/><text x=\"" << number(px(t.box.center().x())) << "\" y=\""
      << number(py(t.box.center().y())) << "\" text-anchor=\"middle\">" << escape(t.id) << " (" << escape(t.status)
      << ")</text></a>";
  }
  for (const auto& c : run.camera_centres)
    s << "<circle cx=\"" << number(px(c.x())) << "\" cy=\"" << number(py(c.y())) << "\" r=\"2.5\" fill=\"#1f5fbf\"/>";
  s << "</svg>";
  return s.str();
}

// Horizontal bars: seconds per node instance, summed over tiles, global nodes included.
std::string timing_svg(const RunSummary& run) {
  std::map<std::string, double> total = run.global_node_seconds;
  for (const auto& t : run.tiles)
    for (const auto& [node, seconds] : t.node_seconds) total[node] += seconds;
  if (total.empty()) return "<p>No timings.</p>";
  std::vector<std::pair<std::string, double>> bars(total.begin(), total.end());
  std::sort(bars.begin(), bars.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  double sum = 0, longest = 0;
  for (const auto& b : bars) {
    sum += b.second;
    longest = std::max(longest, b.second);
  }
  const int row = 22, label = 170, width = 420;
  std::ostringstream s;
  s << "<svg class=\"timing\" width=\"" << label + width + 140 << "\" height=\"" << row * bars.size() + 4 << "\">";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const double len = longest > 0 ? width * bars[i].second / longest : 0;
    const auto y = row * i;
    s << "<text x=\"" << label - 6 << "\" y=\"" << y + 15 << "\" text-anchor=\"end\">" << escape(bars[i].first)
      << "</text><rect x=\"" << label << "\" y=\"" << y + 3 << "\" width=\"" << number(len) << "\" height=\""
      << row - 6 << "\" fill=\"" << css_colour(label_colour(static_cast<std::int64_t>(i))) << "\"/><text x=\""
      << number(label + len + 6) << "\" y=\"" << y + 15 << "\">" << number(bars[i].second) << " s ("
      << number(sum > 0 ? 100 * bars[i].second / sum : 0, 0) << "%)</text>";
  }
  s << "</svg>";
  return s.str();
}

std::string picture(const std::string& file, const std::string& caption) {
  if (file.empty()) return "";
  return "<figure><a href=\"" + escape(file) + "\"><img src=\"" + escape(file) + "\" alt=\"" + escape(caption) +
         "\"></a><figcaption>" + escape(caption) + "</figcaption></figure>";
}

std::string evaluation_table(const nlohmann::json& evaluation) {
  if (!evaluation.is_object() || evaluation.empty()) return "";
  std::ostringstream s;
  s << "<h2>Quality (utexgen eval)</h2><table>";
  // Top-level numbers, and those one level down (seams, faces) prefixed by their group.
  auto row = [&s](const std::string& key, const nlohmann::json& value) {
    if (value.is_number()) s << "<tr><th>" << escape(key) << "</th><td>" << number(value.get<double>(), 4) << "</td></tr>";
  };
  for (const auto& [key, value] : evaluation.items()) {
    row(key, value);
    if (value.is_object())
      for (const auto& [inner, inner_value] : value.items()) row(key + "." + inner, inner_value);
  }
  s << "</table>";
  return s.str();
}

}  // namespace

void write_html_report(const RunSummary& run, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>utexgen run: " << escape(run.pipeline)
       << "</title><style>"
          "body{font-family:sans-serif;margin:24px;color:#222;max-width:1400px}"
          "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
          "th{background:#f3f3f3}figure{display:inline-block;margin:6px;vertical-align:top}"
          "img{max-width:420px;image-rendering:pixelated;border:1px solid #aaa}figcaption{font-size:12px}"
          ".failed{color:#b00}svg text{font-size:12px}"
          "</style></head><body>";
  html << "<h1>utexgen run</h1><p>Pipeline <b>" << escape(run.pipeline) << "</b> on scene <code>" << escape(run.scene)
       << "</code>: " << run.tiles.size() << " tiles, " << number(run.wall_seconds) << " s wall";
  if (run.peak_rss_mib > 0) html << ", peak RSS " << number(run.peak_rss_mib, 0) << " MiB";
  html << ".</p>";

  std::size_t failed = 0;
  for (const auto& t : run.tiles) failed += t.status == "failed";
  if (failed > 0) {
    html << "<h2 class=\"failed\">" << failed << " failed tile(s)</h2><ul>";
    for (const auto& t : run.tiles)
      if (t.status == "failed") html << "<li class=\"failed\"><b>" << escape(t.id) << "</b>: " << escape(t.error) << "</li>";
    html << "</ul>";
  }

  html << evaluation_table(run.evaluation);
  html << "<h2>Tile layout</h2><p>Tiles seen from above (green: textured, blue: unchanged and skipped, red: "
          "failed); dots are camera centres.</p>"
       << layout_svg(run);
  html << "<h2>Where the time went</h2>" << timing_svg(run);

  if (!run.borders.empty()) {
    html << "<h2>Tile borders: " << escape(run.before_label) << " (left) and this run (right)</h2>";
    for (const auto& b : run.borders)
      html << "<div>" << picture(b.before, b.title + " — " + run.before_label) << picture(b.after, b.title + " — this run")
           << "</div>";
  }

  html << "<h2>Tiles</h2>";
  for (const auto& t : run.tiles) {
    html << "<h3 id=\"tile-" << escape(t.id) << "\">Tile " << escape(t.id) << " — " << escape(t.status) << "</h3>";
    if (!t.error.empty()) html << "<p class=\"failed\">" << escape(t.error) << "</p>";
    if (!t.numbers.empty()) {
      html << "<details><summary>" << t.numbers.size() << " counts from the nodes</summary><table>";
      for (const auto& [k, v] : t.numbers) html << "<tr><th>" << escape(k) << "</th><td>" << number(v) << "</td></tr>";
      html << "</table></details>";
    }
    html << picture(t.patch_map, "patch map: faces coloured by chosen photo (white: filled from the faces around them, magenta: untextured)")
         << picture(t.adjustment_map, "colour adjustment per face (grey = none; brighter/darker = the photo raised/lowered there, "
                                     "per channel: a tint is a white-balance correction; magenta: untextured)")
         << picture(t.textured, "textured tile from above");
  }
  html << "</body></html>\n";

  core::write_file_atomically(dir / "index.html", [&](std::ostream& out) { out << html.str(); });
}

}  // namespace utx::report
