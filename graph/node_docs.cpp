#include "graph/node_docs.h"

#include <sstream>

namespace utx::graph {

namespace {

std::string number(double v) {
  nlohmann::json j = v;
  if (v == static_cast<double>(static_cast<long long>(v))) j = static_cast<long long>(v);
  return j.dump();
}

std::string concurrency_text(int c) { return c == kUnlimited ? "unlimited" : std::to_string(c) + " tile(s) at once"; }

std::string scope_text(Scope s) {
  switch (s) {
    case Scope::Global: return "global (once per run)";
    case Scope::AfterTiles: return "after the tiles (once per run)";
    case Scope::PerTile: break;
  }
  return "per tile";
}

// Markdown table cells must not contain '|'.
std::string cell(std::string text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

namespace {

void param_text(std::ostream& out, const ParamSpec& p) {
  out << "  " << p.name << " : " << to_string(p.kind) << " = " << p.default_value.dump();
  const std::string constraint = describe_constraint(p);
  if (!constraint.empty()) out << "  " << constraint;
  if (!p.affects_result) out << "  (does not affect results)";
  out << "\n      " << p.doc << "\n";
}

void param_table_markdown(std::ostream& out, const std::vector<const ParamSpec*>& params) {
  out << "| parameter | kind | default | range | doc |\n|---|---|---|---|---|\n";
  for (const ParamSpec* p : params)
    out << "| `" << p->name << "` | " << to_string(p->kind) << " | `" << cell(p->default_value.dump()) << "` | "
        << cell(describe_constraint(*p)) << " | " << cell(p->doc) << (p->affects_result ? "" : " (does not affect results)")
        << " |\n";
  out << "\n";
}

// The contract as the registry holds it; for a type defined by its first descriptor, that one's.
struct Contract {
  std::string doc;
  Scope scope = Scope::PerTile;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<const ParamSpec*> shared;
};

Contract contract_of(const Registry& registry, const std::string& type) {
  Contract c;
  if (const NodeType* t = registry.type(type)) {
    c.doc = t->doc;
    c.scope = t->scope;
    c.inputs = t->inputs;
    c.outputs = t->outputs;
    for (const auto& p : t->params) c.shared.push_back(&p);
  }
  return c;
}

// "depth_map, rays_only": the implementations that require an input the type leaves optional.
std::string required_by(const Registry& registry, const std::string& type, const std::string& port) {
  std::string names;
  for (const NodeDescriptor* d : registry.impls(type))
    for (const PortSpec* p : registry.required_optional_inputs(*d))
      if (p->name == port) names += (names.empty() ? "`" : ", `") + d->impl + "`";
  return names;
}

std::string required_list(const Registry& registry, const NodeDescriptor& d, const char* quote) {
  std::string list;
  for (const PortSpec* p : registry.required_optional_inputs(d))
    list += (list.empty() ? std::string{} : std::string(", ")) + quote + p->name + quote;
  return list;
}

}  // namespace

std::string describe_constraint(const ParamSpec& spec) {
  if (spec.kind == ParamKind::Enum) {
    std::string list;
    for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
    return "one of: " + list;
  }
  if (spec.min && spec.max) return "[" + number(*spec.min) + ", " + number(*spec.max) + "]";
  if (spec.min) return ">= " + number(*spec.min);
  if (spec.max) return "<= " + number(*spec.max);
  return {};
}

std::string describe_node_text(const NodeDescriptor& d) {
  std::ostringstream out;
  out << d.type << "/" << d.impl << (d.default_impl ? " (default)" : "") << "  version " << d.version << "\n";
  out << "  " << d.doc << "\n";
  out << "  scope: " << scope_text(d.scope) << "; concurrency: " << concurrency_text(d.concurrency) << "\n";
  out << "inputs:\n";
  if (d.inputs.empty()) out << "  (none)\n";
  for (const auto& p : d.inputs)
    out << "  " << p.name << " : " << p.type << (p.optional ? " (optional)" : "") << "  " << p.doc << "\n";
  out << "outputs:\n";
  for (const auto& p : d.outputs) out << "  " << p.name << " : " << p.type << "  " << p.doc << "\n";
  out << "parameters:\n";
  if (d.params.empty()) out << "  (none)\n";
  for (const auto& p : d.params) param_text(out, p);
  return out.str();
}


std::string describe_type_text(const Registry& registry, const std::string& type) {
  const Contract c = contract_of(registry, type);
  std::ostringstream out;
  out << type << "\n";
  if (!c.doc.empty()) out << "  " << c.doc << "\n";
  out << "  scope: " << scope_text(c.scope) << "\n";
  out << "inputs:\n";
  if (c.inputs.empty()) out << "  (none)\n";
  for (const auto& p : c.inputs) {
    out << "  " << p.name << " : " << p.type;
    if (p.optional) {
      std::string by = required_by(registry, type, p.name);
      std::erase(by, '`');
      out << (by.empty() ? " (optional)" : " (optional; required by " + by + ")");
    }
    out << "  " << p.doc << "\n";
  }
  out << "outputs:\n";
  for (const auto& p : c.outputs) out << "  " << p.name << " : " << p.type << "  " << p.doc << "\n";
  out << "shared parameters:\n";
  if (c.shared.empty()) out << "  (none)\n";
  for (const ParamSpec* p : c.shared) param_text(out, *p);
  for (const NodeDescriptor* d : registry.impls(type)) {
    out << "\nimpl " << d->impl << (d->default_impl ? " (default)" : "") << "  version " << d->version
        << "; concurrency: " << concurrency_text(d->concurrency) << "\n";
    out << "  " << d->doc << "\n";
    const std::string required = required_list(registry, *d, "");
    if (!required.empty()) out << "  requires: " << required << "\n";
    out << "own parameters:\n";
    const auto own = registry.own_params(*d);
    if (own.empty()) out << "  (none)\n";
    for (const ParamSpec* p : own) param_text(out, *p);
  }
  return out.str();
}

std::string describe_type_markdown(const Registry& registry, const std::string& type) {
  const Contract c = contract_of(registry, type);
  std::ostringstream out;
  out << "# " << type << "\n\n"
      << "<!-- generated by `utexgen nodes --markdown`; edit the node registrations, not this file -->\n\n";
  if (!c.doc.empty()) out << c.doc << "\n\n";
  out << "Scope: " << scope_text(c.scope) << ". Every implementation has these ports";
  out << (c.shared.empty() ? "." : " and shared parameters.") << "\n\n";
  out << "| port | direction | type | doc |\n|---|---|---|---|\n";
  for (const auto& p : c.inputs) {
    std::string direction = "in";
    if (p.optional) {
      const std::string by = required_by(registry, type, p.name);
      direction += by.empty() ? " (optional)" : " (optional; required by " + by + ")";
    }
    out << "| `" << p.name << "` | " << direction << " | " << p.type << " | " << cell(p.doc) << " |\n";
  }
  for (const auto& p : c.outputs) out << "| `" << p.name << "` | out | " << p.type << " | " << cell(p.doc) << " |\n";
  out << "\n";
  if (!c.shared.empty()) param_table_markdown(out, c.shared);
  for (const NodeDescriptor* d : registry.impls(type)) {
    out << "## impl `" << d->impl << "`" << (d->default_impl ? " (default)" : "") << "\n\n"
        << d->doc << "\n\n"
        << "Concurrency: " << concurrency_text(d->concurrency) << ". Version: " << d->version << ".";
    const std::string required = required_list(registry, *d, "`");
    if (!required.empty()) out << " Requires: " << required << ".";
    out << "\n\n";
    const auto own = registry.own_params(*d);
    if (own.empty()) {
      out << (c.shared.empty() ? "No parameters.\n\n" : "No parameters of its own.\n\n");
      continue;
    }
    if (!c.shared.empty()) out << "Its own parameters:\n\n";
    param_table_markdown(out, own);
  }
  return out.str();
}

}  // namespace utx::graph
