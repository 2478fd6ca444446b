#include "graph/diagnostics.h"

#include <algorithm>

namespace utx::graph {

const char* to_string(DiagnosticKind kind) {
  switch (kind) {
    case DiagnosticKind::Io: return "io";
    case DiagnosticKind::Syntax: return "syntax";
    case DiagnosticKind::Limit: return "limit";
    case DiagnosticKind::Structure: return "structure";
    case DiagnosticKind::UnknownType: return "unknown-type";
    case DiagnosticKind::UnknownImpl: return "unknown-impl";
    case DiagnosticKind::UnknownParameter: return "unknown-parameter";
    case DiagnosticKind::InvalidParameter: return "invalid-parameter";
    case DiagnosticKind::UnknownPort: return "unknown-port";
    case DiagnosticKind::UnconnectedInput: return "unconnected-input";
    case DiagnosticKind::PortTypeMismatch: return "port-type-mismatch";
    case DiagnosticKind::ScopeMismatch: return "scope-mismatch";
    case DiagnosticKind::UnknownSource: return "unknown-source";
    case DiagnosticKind::UnknownNode: return "unknown-node";
    case DiagnosticKind::Cycle: return "cycle";
    case DiagnosticKind::Plugin: return "plugin";
    case DiagnosticKind::MissingOutput: return "missing-output";
  }
  return "?";
}

std::size_t Diagnostics::count(DiagnosticKind kind) const {
  return static_cast<std::size_t>(
      std::count_if(items_.begin(), items_.end(), [kind](const Diagnostic& d) { return d.kind == kind; }));
}

std::string Diagnostics::format(const std::string& origin) const {
  std::string text;
  for (const auto& d : items_) {
    text += origin;
    if (!d.location.empty()) text += (text.empty() ? "" : ": ") + d.location;
    text += ": error: " + d.message + "\n";
  }
  if (not_kept_ > 0)
    text += origin + ": error: " + std::to_string(not_kept_) + " more problem(s), not listed (only the first " +
            std::to_string(kMaxKept) + " are)\n";
  return text;
}

}  // namespace utx::graph
