#include "scene/odm_coords.h"

#include "scene/text_lines.h"

namespace utx::scene {

std::optional<UtmPosition> parse_odm_coords(std::string_view text, const std::string& file, std::vector<std::string>& problems) {
  TextLines lines(text);
  std::string_view line;
  const auto at = [&] { return file + ":" + std::to_string(lines.line_number()); };
  if (!lines.next_nonblank(line)) {
    problems.push_back(file + ": empty file (expected 'WGS84 UTM <zone><N|S>' and the offset)");
    return std::nullopt;
  }
  std::vector<std::string_view> words = split_words(line);
  UtmPosition utm;
  bool ok = words.size() == 3 && words[0] == "WGS84" && words[1] == "UTM" && words[2].size() >= 2;
  if (ok) {
    const char hemisphere = words[2].back();
    std::size_t zone = 0;
    ok = (hemisphere == 'N' || hemisphere == 'S') && parse_count(words[2].substr(0, words[2].size() - 1), zone) && zone >= 1 &&
         zone <= 60;
    utm.zone = static_cast<int>(zone);
    utm.north = hemisphere == 'N';
  }
  if (!ok) {
    problems.push_back(at() + ": expected 'WGS84 UTM <zone 1-60><N|S>', got " + quote_line(line) +
                       " (other coordinate systems are not supported)");
    return std::nullopt;
  }
  if (!lines.next_nonblank(line)) {
    problems.push_back(file + ": the file ends before the offset '<easting> <northing>'");
    return std::nullopt;
  }
  words = split_words(line);
  if (words.size() != 2 || !parse_finite(words[0], utm.easting) || !parse_finite(words[1], utm.northing) ||
      !(utm.easting > 0 && utm.easting < 1e6) || !(utm.northing >= 0 && utm.northing <= 1e7)) {
    problems.push_back(at() + ": expected the offset '<easting 0-1000000> <northing 0-10000000>' in metres, got " + quote_line(line));
    return std::nullopt;
  }
  return utm;
}

}  // namespace utx::scene
