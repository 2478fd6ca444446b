#pragma once
// Problems found in a pipeline (or on the command line), each with where it is. Validation collects
// all of them before reporting, so the user fixes a file in one pass.

#include <stdexcept>
#include <string>
#include <vector>

namespace utx::graph {

// What a problem is, so callers and tests tell problems apart without matching message text.
enum class DiagnosticKind {
  Io,                 // the file cannot be read or is not a file
  Syntax,             // not valid JSON
  Limit,              // larger or deeper than the loader accepts
  Structure,          // a misshapen, unknown or duplicate key; a bad node name; a bad --set
  UnknownType,        // no such node type
  UnknownImpl,        // no such implementation, or no default to choose
  UnknownParameter,   // the implementation declares no such parameter
  InvalidParameter,   // wrong kind, out of range, not one of the choices
  UnknownPort,        // no such input port, or no such output port on the producer
  UnconnectedInput,   // a required input left unconnected (or, in NodeHarness, not given)
  PortTypeMismatch,   // a connection or packet of another packet type than the port's
  ScopeMismatch,      // fed by a node that runs later (per tile or after the tiles)
  UnknownSource,      // no such run source
  UnknownNode,        // a connection or --set names a node the pipeline lacks
  Cycle,              // nodes that wait for each other
  Plugin,             // a plugin failed to load or register
  MissingOutput,      // process() left a declared output unset or set it to another type
};

const char* to_string(DiagnosticKind kind);

struct Diagnostic {
  DiagnosticKind kind = DiagnosticKind::Structure;
  // A JSON pointer ("/nodes/bake/params/page_size"), "line 3, column 7" for syntax errors,
  // "--set NODE.PARAM" for command-line overrides, or empty for the file as a whole.
  std::string location;
  std::string message;
};

class Diagnostics {
 public:
  // More problems than anyone reads are counted but not kept: a hostile file with millions of
  // mistakes must not cost memory in proportion to its mistakes times their locations.
  static constexpr std::size_t kMaxKept = 1000;

  void error(DiagnosticKind kind, std::string location, std::string message) {
    if (items_.size() < kMaxKept) items_.push_back({kind, std::move(location), std::move(message)});
    else ++not_kept_;
  }
  // True once further problems are only counted: callers whose locations are costly to build
  // (deep inside a document) may then pass empty strings.
  bool full() const { return items_.size() >= kMaxKept; }
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size() + not_kept_; }  // every problem found, kept or not
  const std::vector<Diagnostic>& items() const { return items_; }  // the first kMaxKept
  std::size_t count(DiagnosticKind kind) const;                    // among the kept ones

  // One line per kept problem: "<origin>: <location>: <message>", then one saying how many more
  // were found, if any.
  std::string format(const std::string& origin) const;

 private:
  std::vector<Diagnostic> items_;
  std::size_t not_kept_ = 0;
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
