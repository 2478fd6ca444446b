#pragma once
// Line-by-line reading of the whitespace-separated text exports of SfM tools (NVM, Bundler), with
// the line numbers their error messages name.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace utx::scene {

class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {}
  // The next line without its end (LF or CRLF); false at the end of the text.
  bool next(std::string_view& line);
  // The next line holding anything but blanks; false at the end of the text.
  bool next_nonblank(std::string_view& line);
  std::size_t line_number() const { return line_; }  // of the line returned last
  bool at_end() const { return position_ >= text_.size(); }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t line_ = 0;
};

// The blank-separated words of a line (spaces, tabs).
std::vector<std::string_view> split_words(std::string_view line);
// A whole word as a finite double / a non-negative integer; false for anything else.
bool parse_finite(std::string_view word, double& value);
bool parse_count(std::string_view word, std::size_t& value);
// A line as it may appear in a message: at most 80 characters, with a note of the length cut.
std::string quote_line(std::string_view line);

}  // namespace utx::scene
