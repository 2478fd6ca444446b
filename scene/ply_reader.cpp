// A PLY reader of our own rather than OpenMesh's: OpenMesh builds a half-edge structure while
// loading and drops faces that would make it non-manifold (we must keep and count them), and it
// cannot say which element of a broken file is wrong. This reader loads the file into memory in
// one read, once its header says the file is what it claims, and decodes ASCII, binary little- and
// big-endian. Whatever follows the declared elements is refused (docs/scene-format.md).

#include <algorithm>
#include <bit>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/input_file.h"
#include "scene/srgb.h"
#include "scene/mesh_readers.h"

namespace utx::scene {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool scalar_from_name(const std::string& name, Scalar& out) {
  struct Entry { const char* name; Scalar type; };
  static const Entry kEntries[] = {
      {"char", Scalar::Int8},     {"int8", Scalar::Int8},     {"uchar", Scalar::UInt8},   {"uint8", Scalar::UInt8},
      {"short", Scalar::Int16},   {"int16", Scalar::Int16},   {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},
      {"int", Scalar::Int32},     {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},   {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64}};
  for (const Entry& e : kEntries) {
    if (name == e.name) {
      out = e.type;
      return true;
    }
  }
  return false;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;
  bool is_list = false;
  Scalar count_type = Scalar::UInt8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

class MeshFileError {
 public:
  explicit MeshFileError(std::string name) : file_(std::move(name)) {}
  [[noreturn]] void fail(const std::string& what) const { throw MeshError("mesh '" + file_ + "': " + what); }

 private:
  std::string file_;
};

// Decodes binary scalars from the in-memory file, checking bounds so a truncated file is reported
// with the element being read instead of reading past the end.
class BinaryCursor {
 public:
  BinaryCursor(const char* data, std::size_t size, bool swap) : data_(data), size_(size), swap_(swap) {}
  bool read(Scalar type, double& out) {
    const std::size_t n = scalar_size(type);
    if (pos_ + n > size_) return false;
    unsigned char bytes[8];
    std::memcpy(bytes, data_ + pos_, n);
    pos_ += n;
    if (swap_) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(bytes[i], bytes[n - 1 - i]);
    }
    switch (type) {
      case Scalar::Int8: { std::int8_t v; std::memcpy(&v, bytes, 1); out = v; break; }
      case Scalar::UInt8: out = bytes[0]; break;
      case Scalar::Int16: { std::int16_t v; std::memcpy(&v, bytes, 2); out = v; break; }
      case Scalar::UInt16: { std::uint16_t v; std::memcpy(&v, bytes, 2); out = v; break; }
      case Scalar::Int32: { std::int32_t v; std::memcpy(&v, bytes, 4); out = v; break; }
      case Scalar::UInt32: { std::uint32_t v; std::memcpy(&v, bytes, 4); out = v; break; }
      case Scalar::Float32: { float v; std::memcpy(&v, bytes, 4); out = v; break; }
      case Scalar::Float64: { double v; std::memcpy(&v, bytes, 8); out = v; break; }
    }
    return true;
  }

  std::size_t position() const { return pos_; }

 private:
  const char* data_;
  std::size_t size_;
  bool swap_;
  std::size_t pos_ = 0;
};

// ASCII PLY holds one element per line; a value missing from a line is an error of that line
// rather than being taken from the next one.
class AsciiCursor {
 public:
  AsciiCursor(const char* data, std::size_t size, std::size_t first_line) : data_(data), size_(size), line_(first_line) {}
  bool read(double& out) {
    while (pos_ < size_ && (data_[pos_] == ' ' || data_[pos_] == '\t' || data_[pos_] == '\r')) ++pos_;
    if (pos_ >= size_ || data_[pos_] == '\n') return false;
    std::size_t len = 0;
    while (pos_ + len < size_ && !std::isspace(static_cast<unsigned char>(data_[pos_ + len]))) ++len;
    const std::string token(data_ + pos_, len);
    pos_ += len;
    char* end = nullptr;
    out = std::strtod(token.c_str(), &end);
    return end == token.c_str() + token.size();
  }
  // Skips blank lines so that the next read starts an element; returns its line number.
  std::size_t begin_element() {
    while (true) {
      std::size_t p = pos_;
      while (p < size_ && (data_[p] == ' ' || data_[p] == '\t' || data_[p] == '\r')) ++p;
      if (p < size_ && data_[p] == '\n') {
        pos_ = p + 1;
        ++line_;
        continue;
      }
      return line_;
    }
  }
  void end_element() {
    while (pos_ < size_ && data_[pos_] != '\n') ++pos_;
    if (pos_ < size_) {
      ++pos_;
      ++line_;
    }
  }
  std::size_t position() const { return pos_; }
  std::size_t line() const { return line_; }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t line_;
  std::size_t pos_ = 0;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
  std::size_t body_first_line = 0;
};

// A header is a few hundred bytes; this bound keeps a file that never ends its header (or is not a
// PLY file past its first line) from being scanned, or read, whole.
constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

// What may follow the last declared element of a binary file: the newline or padding some writers
// add. More means the header's counts do not describe the data, and the rest would be dropped.
constexpr std::size_t kBinaryTrailingTolerance = 64;

// How much of an ASCII file's end is looked at for binary bytes before the file is read.
constexpr std::size_t kPlyTextTailBytes = 4096;

// A header line as quoted in a message: a line of a file that is no PLY file can be a megabyte long.
std::string shown(std::string_view text) {
  constexpr std::size_t kShown = 80;
  if (text.size() <= kShown) return std::string(text);
  return std::string(text.substr(0, kShown)) + "... (" + std::to_string(text.size()) + " characters)";
}

// `bytes` is the file, or its first kMaxHeaderBytes when the file is `file_size` bytes long.
Header parse_header(std::string_view bytes_given, std::uintmax_t file_size, const MeshFileError& err) {
  const std::string_view bytes = bytes_given.substr(0, kMaxHeaderBytes);
  Header header;
  std::size_t pos = 0, line_number = 0;
  bool saw_format = false;
  const auto fail_unended = [&] {
    err.fail("header has no 'end_header' line in its first " + std::to_string(kMaxHeaderBytes) +
             " bytes (a PLY header is at most that long)");
  };
  auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t end = pos;
    while (end < bytes.size() && bytes[end] != '\n') ++end;
    if (end == bytes.size() && file_size > bytes.size()) {  // the line goes on past the bound
      if (line_number == 0) err.fail("not a PLY file (first line is not 'ply')");
      fail_unended();
    }
    line.assign(bytes.substr(pos, end - pos));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end < bytes.size() ? end + 1 : end;
    ++line_number;
    return true;
  };
  std::string line;
  if (!next_line(line) || line != "ply") err.fail("not a PLY file (first line is not 'ply')");
  while (true) {
    if (!next_line(line)) {
      if (file_size > bytes.size()) fail_unended();
      err.fail("header has no 'end_header' line");
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    auto where = [&] { return "header line " + std::to_string(line_number); };
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii") header.format = Format::Ascii;
      else if (name == "binary_little_endian") header.format = Format::BinaryLittle;
      else if (name == "binary_big_endian") header.format = Format::BinaryBig;
      else err.fail(where() + ": unknown format '" + name + "'");
      saw_format = true;
    } else if (keyword == "element") {
      Element e;
      std::string count_text;
      words >> e.name >> count_text;
      const char* count_end = count_text.data() + count_text.size();
      const auto [parsed_end, parse_error] = std::from_chars(count_text.data(), count_end, e.count);
      if (e.name.empty() || count_text.empty() || parse_error != std::errc{} || parsed_end != count_end)
        err.fail(where() + ": malformed element line '" + shown(line) + "' (expected 'element NAME COUNT')");
      header.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (header.elements.empty()) err.fail(where() + ": property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!scalar_from_name(count_type, p.count_type) || !scalar_from_name(item_type, p.type) || p.name.empty())
          err.fail(where() + ": malformed list property '" + shown(line) + "'");
      } else {
        words >> p.name;
        if (!scalar_from_name(type, p.type) || p.name.empty()) err.fail(where() + ": malformed property '" + shown(line) + "'");
      }
      header.elements.back().properties.push_back(p);
    } else {
      err.fail(where() + ": unknown keyword '" + shown(keyword) + "'");
    }
  }
  if (!saw_format) err.fail("header has no 'format' line");
  header.body_offset = pos;
  header.body_first_line = line_number + 1;
  return header;
}

// The fewest bytes one item of `e` can take: a binary scalar's size (a list's count alone), or in
// ASCII one character per value.
std::size_t min_item_bytes(const Element& e, Format format) {
  std::size_t bytes = 0;
  for (const Property& p : e.properties)
    bytes += format == Format::Ascii ? 1 : scalar_size(p.is_list ? p.count_type : p.type);
  return bytes;
}

// Element counts come from the header and could claim billions of items in a small file: check
// them against the bytes that are really there before reserving anything.
void check_counts_fit_file(const Header& header, std::size_t file_size, const MeshFileError& err) {
  std::size_t remaining = file_size - header.body_offset;
  for (const Element& e : header.elements) {
    const std::size_t per_item = min_item_bytes(e, header.format);
    if (per_item == 0 || e.count == 0) continue;
    if (e.count > remaining / per_item) {
      err.fail("the header declares " + std::to_string(e.count) + " '" + e.name + "' elements of at least " +
               std::to_string(per_item) + " byte(s) each, but the file is " + std::to_string(file_size) +
               " bytes long (" + std::to_string(file_size - header.body_offset) + " after the header)");
    }
    remaining -= e.count * per_item;
  }
}

// The most bytes one binary item of `e` can take: a list holds at most what its count type can say,
// and no more than the reader's limit on a list's length.
constexpr double kMaxListLength = 1e6;

std::uintmax_t max_binary_item_bytes(const Element& e) {
  std::uintmax_t bytes = 0;
  for (const Property& p : e.properties) {
    if (!p.is_list) {
      bytes += scalar_size(p.type);
      continue;
    }
    double longest = kMaxListLength;
    switch (p.count_type) {
      case Scalar::Int8: longest = 127; break;
      case Scalar::UInt8: longest = 255; break;
      case Scalar::Int16: longest = 32767; break;
      case Scalar::UInt16: longest = 65535; break;
      default: break;
    }
    bytes += scalar_size(p.count_type) + static_cast<std::uintmax_t>(longest) * scalar_size(p.type);
  }
  return bytes;
}

// A binary file far larger than its header lets it be is refused before its body is read: the
// header cannot describe what is there (a mesh with gigabytes of something else appended).
void check_binary_file_not_larger_than_declared(const Header& header, std::uintmax_t file_size, const MeshFileError& err) {
  if (header.format == Format::Ascii) return;
  constexpr std::uintmax_t kUnbounded = std::numeric_limits<std::uintmax_t>::max();
  std::uintmax_t most = 0;
  for (const Element& e : header.elements) {
    const std::uintmax_t per_item = max_binary_item_bytes(e);
    if (per_item != 0 && e.count > (kUnbounded - most) / per_item) return;  // no bound worth checking
    most += e.count * per_item;
  }
  const std::uintmax_t body = file_size - header.body_offset;
  if (body > most + kBinaryTrailingTolerance)
    err.fail("the file is " + std::to_string(file_size) + " bytes, but the elements its header declares take at most " +
             std::to_string(most) + " bytes after the header; the other " + std::to_string(body - most) +
             " bytes are not described by the header");
}

// What follows the last declared element: a few bytes in a binary file, white space in an ASCII one.
void check_nothing_follows(std::string_view body, std::size_t used, std::size_t last_line, const Header& header,
                           const MeshFileError& err) {
  const std::size_t left = body.size() - std::min(used, body.size());
  if (header.format != Format::Ascii) {
    if (left > kBinaryTrailingTolerance)
      err.fail(std::to_string(left) + " bytes follow the last element the header declares (at most " +
               std::to_string(kBinaryTrailingTolerance) + " may); the header's element counts do not describe the file");
    return;
  }
  const std::size_t junk = body.find_first_not_of(" \t\r\n\f\v", used);
  if (junk == std::string_view::npos) return;
  const std::size_t line = last_line + static_cast<std::size_t>(std::count(body.begin() + static_cast<std::ptrdiff_t>(used),
                                                                           body.begin() + static_cast<std::ptrdiff_t>(junk), '\n'));
  err.fail("line " + std::to_string(line) + ": data after the last element the header declares; the header's element "
           "counts do not describe the file");
}

int find_property(const Element& e, const char* name) {
  for (std::size_t i = 0; i < e.properties.size(); ++i)
    if (e.properties[i].name == name) return static_cast<int>(i);
  return -1;
}

// An index value as read, which may be fractional, negative, huge or not a number at all.
std::string format_index(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream text;
  text << v;
  return text.str();
}

float colour_channel(double value, Scalar type) {
  // Integer colours are 8/16-bit sRGB; float colours are taken as already in [0, 1] sRGB.
  double unit = value;
  if (type == Scalar::UInt8 || type == Scalar::Int8) unit = value / 255.0;
  else if (type == Scalar::UInt16 || type == Scalar::Int16) unit = value / 65535.0;
  return srgb_to_linear(static_cast<float>(std::clamp(unit, 0.0, 1.0)));
}

}  // namespace

// The header is read first, at most kMaxHeaderBytes of it. Then, before the body is read, an ASCII
// file looks at its end for bytes no text holds (a text file with zeros appended) and a binary one
// compares its size with what its header declares.
TriangleMesh read_ply(const std::filesystem::path& path, const Eigen::Vector3d& origin) {
  const MeshFileError err(path.string());
  if (const std::string problem = core::input_file_problem(path); !problem.empty()) err.fail(problem);
  std::ifstream in(path, std::ios::binary);
  if (!in) err.fail("cannot open the file");
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  if (end < 0) err.fail("cannot read the file");
  const auto size = static_cast<std::uintmax_t>(end);
  std::string bytes(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kMaxHeaderBytes)), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) err.fail("cannot read the file");
  const Header header = parse_header(bytes, size, err);
  check_counts_fit_file(header, size, err);
  check_binary_file_not_larger_than_declared(header, size, err);
  if (header.format == Format::Ascii)
    if (const auto at = core::binary_byte_near_end(path, kPlyTextTailBytes))
      err.fail("the header says 'format ascii', but byte " + std::to_string(*at) + " of the file's " + std::to_string(size) +
               " is not text: the file does not end as an ASCII PLY file does");
  const std::size_t header_part = bytes.size();
  bytes.resize(static_cast<std::size_t>(size));
  if (size > header_part && !in.read(bytes.data() + header_part, static_cast<std::streamsize>(size - header_part)))
    err.fail("cannot read the file");
  return parse_ply(bytes, path.string(), origin);
}

TriangleMesh parse_ply(std::string_view bytes, const std::string& name, const Eigen::Vector3d& origin) {
  const MeshFileError err(name);
  const Header header = parse_header(bytes, bytes.size(), err);
  check_counts_fit_file(header, bytes.size(), err);
  check_binary_file_not_larger_than_declared(header, bytes.size(), err);

  const Element* vertex_element = nullptr;
  const Element* face_element = nullptr;
  for (const Element& e : header.elements) {
    if (e.name == "vertex") vertex_element = &e;
    if (e.name == "face") face_element = &e;
  }
  if (!vertex_element) err.fail("no 'vertex' element");
  const int ix = find_property(*vertex_element, "x"), iy = find_property(*vertex_element, "y"),
            iz = find_property(*vertex_element, "z");
  if (ix < 0 || iy < 0 || iz < 0) err.fail("the vertex element lacks x, y or z");
  if (vertex_element->count > std::numeric_limits<std::uint32_t>::max())
    err.fail("the header declares " + std::to_string(vertex_element->count) + " vertices; at most 2^32 - 1 are supported");
  int ir = find_property(*vertex_element, "red"), ig = find_property(*vertex_element, "green"),
      ib = find_property(*vertex_element, "blue");
  if (ir < 0 || ig < 0 || ib < 0) {
    ir = find_property(*vertex_element, "r");
    ig = find_property(*vertex_element, "g");
    ib = find_property(*vertex_element, "b");
  }
  const bool has_colours = ir >= 0 && ig >= 0 && ib >= 0;
  int index_property = -1;
  if (face_element) {
    index_property = find_property(*face_element, "vertex_indices");
    if (index_property < 0) index_property = find_property(*face_element, "vertex_index");
    if (index_property < 0 || !face_element->properties[index_property].is_list)
      err.fail("the face element has no 'vertex_indices' list");
  }

  TriangleMesh mesh;
  mesh.vertices.reserve(vertex_element->count);
  if (has_colours) mesh.vertex_colors.reserve(vertex_element->count);
  if (face_element) mesh.faces.reserve(face_element->count);

  const bool ascii = header.format == Format::Ascii;
  const bool swap = (header.format == Format::BinaryBig) == (std::endian::native == std::endian::little);
  BinaryCursor binary(bytes.data() + header.body_offset, bytes.size() - header.body_offset, swap && !ascii);
  AsciiCursor text(bytes.data() + header.body_offset, bytes.size() - header.body_offset, header.body_first_line);

  std::vector<double> values;
  std::vector<std::uint32_t> polygon;
  for (const Element& e : header.elements) {
    if (e.properties.empty()) continue;  // nothing stored, whatever its count
    values.resize(e.properties.size());
    for (std::size_t item = 0; item < e.count; ++item) {
      const std::size_t line = ascii ? text.begin_element() : 0;
      auto where = [&] { return e.name + " " + std::to_string(item) + (ascii ? " (line " + std::to_string(line) + ")" : ""); };
      auto read_value = [&](Scalar type, double& out) {
        const bool ok = ascii ? text.read(out) : binary.read(type, out);
        if (!ok) {
          err.fail(where() + ": " + (ascii ? "missing or malformed value" : "file is truncated") + " (header declares " +
                   std::to_string(e.count) + " " + e.name + " elements)");
        }
      };
      polygon.clear();
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (!p.is_list) {
          read_value(p.type, values[pi]);
          continue;
        }
        double count_value = 0;
        read_value(p.count_type, count_value);
        if (count_value < 0 || count_value > 1e6 || count_value != std::floor(count_value))
          err.fail(where() + ": bad list length " + std::to_string(count_value));
        const auto count = static_cast<std::size_t>(count_value);
        const bool is_index_list = &e == face_element && static_cast<int>(pi) == index_property;
        for (std::size_t k = 0; k < count; ++k) {
          double v = 0;
          read_value(p.type, v);
          if (!is_index_list) continue;
          if (!(v >= 0) || v >= static_cast<double>(vertex_element->count) || v != std::floor(v)) {
            err.fail(where() + ": vertex index " + format_index(v) + " is out of range (the mesh has " +
                     std::to_string(vertex_element->count) + " vertices)");
          }
          polygon.push_back(static_cast<std::uint32_t>(v));
        }
      }
      if (&e == vertex_element) {
        const Eigen::Vector3d p(values[ix], values[iy], values[iz]);
        if (!p.allFinite()) err.fail(where() + ": coordinate is NaN or infinite");
        const Eigen::Vector3f pf = (p - origin).cast<float>();
        if (!pf.allFinite()) err.fail(where() + ": coordinate does not fit a float (even relative to the scene's local origin)");
        mesh.vertices.push_back(pf);
        if (has_colours) {
          const auto& props = e.properties;
          mesh.vertex_colors.emplace_back(colour_channel(values[ir], props[ir].type), colour_channel(values[ig], props[ig].type),
                                          colour_channel(values[ib], props[ib].type));
        }
      } else if (&e == face_element) {
        if (polygon.size() < 3) err.fail(where() + ": a face needs at least 3 vertices, has " + std::to_string(polygon.size()));
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) mesh.faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
      }
      if (ascii) text.end_element();
    }
  }
  const std::string_view body = bytes.substr(header.body_offset);
  check_nothing_follows(body, ascii ? text.position() : binary.position(), text.line(), header, err);
  return mesh;
}

}  // namespace utx::scene
