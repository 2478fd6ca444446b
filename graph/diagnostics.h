#pragma once
// Problems found in a pipeline (or on the command line), each with where it is. Validation collects
// all of them before reporting, so the user fixes a file in one pass.

#include <stdexcept>
#include <string>
#include <vector>

namespace utx::graph {

struct Diagnostic {
  // A JSON pointer ("/nodes/bake/params/page_size"), "line 3, column 7" for syntax errors,
  // "--set NODE.PARAM" for command-line overrides, or empty for the file as a whole.
  std::string location;
  std::string message;
};

class Diagnostics {
 public:
  void error(std::string location, std::string message) {
    items_.push_back({std::move(location), std::move(message)});
  }
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }

  // One line per problem: "<origin>: <location>: <message>".
  std::string format(const std::string& origin) const;

 private:
  std::vector<Diagnostic> items_;
};

// Thrown where a caller wants an exception rather than a list (NodeHarness, Executor misuse).
class ValidationError : public std::invalid_argument {
 public:
  ValidationError(const std::string& origin, Diagnostics diagnostics)
      : std::invalid_argument(diagnostics.format(origin)), diagnostics_(std::move(diagnostics)) {}
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

}  // namespace utx::graph
