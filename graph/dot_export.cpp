#include "graph/dot_export.h"

#include <set>
#include <sstream>

namespace utx::graph {

namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string source_id(const std::string& name) { return "source:" + name; }

std::string node_label(const PipelineNode& node) {
  const NodeDescriptor& d = *node.descriptor;
  std::string label = node.name + "\n" + d.type + "/" + d.impl;
  if (d.scope == Scope::Global) label += "\n(global, once per run)";
  if (d.scope == Scope::AfterTiles) label += "\n(after the tiles, once per run)";
  for (const auto& spec : d.params) {
    const auto& value = node.params.json().at(spec.name);
    if (value != spec.default_value) label += "\n" + spec.name + " = " + value.dump();
  }
  return label;
}

}  // namespace

std::string to_dot(const Pipeline& pipeline) {
  std::ostringstream out;
  out << "digraph " << quoted(pipeline.name.empty() ? "pipeline" : pipeline.name) << " {\n"
      << "  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n  edge [fontname=\"Helvetica\", fontsize=9];\n";
  std::set<std::string> used_sources;
  for (const auto& node : pipeline.nodes)
    for (const auto& [port, c] : node.inputs)
      if (c.from_source) used_sources.insert(c.node);
  for (const auto& source : pipeline.sources) {
    if (!used_sources.contains(source.name)) continue;
    const bool global = source.scope == Scope::Global;
    out << "  " << quoted(source_id(source.name)) << " [shape=ellipse, style=" << (global ? "filled" : "\"filled,dashed\"")
        << ", fillcolor=" << (global ? "\"#d9d9d9\"" : "\"#f2f2f2\"") << ", label="
        << quoted(source.name + "\n" + source.type + (global ? " (global source)" : " (per-tile source)")) << "];\n";
  }
  for (const auto& node : pipeline.nodes) {
    const bool global = node.scope() != Scope::PerTile;
    out << "  " << quoted(node.name) << " [shape=" << (global ? "box3d" : "box")
        << ", style=" << (global ? "\"filled,bold\", fillcolor=\"#cfe2ff\"" : "rounded") << ", label=" << quoted(node_label(node))
        << "];\n";
  }
  for (const auto& node : pipeline.nodes)
    for (const auto& [port, c] : node.inputs) {
      std::string type;
      for (const auto& p : node.descriptor->inputs)
        if (p.name == port) type = p.type;
      const std::string from = c.from_source ? source_id(c.node) : c.node;
      const std::string label = (c.from_source ? port : c.port + " -> " + port) + "\n" + type;
      out << "  " << quoted(from) << " -> " << quoted(node.name) << " [label=" << quoted(label) << "];\n";
    }
  out << "}\n";
  return out.str();
}

}  // namespace utx::graph
