#include "graph/registry.h"

#include <algorithm>
#include <set>

namespace utx::graph {

namespace {

using Problems = std::string;

void add_problem(Problems& problems, const std::string& p) { problems += (problems.empty() ? "" : "; ") + p; }

void port_problems(const std::vector<PortSpec>& inputs, const std::vector<PortSpec>& outputs, Problems& problems) {
  std::set<std::string> names;
  for (const auto& p : inputs) {
    if (p.name.empty() || p.type.empty()) add_problem(problems, "input port without name or type");
    if (!names.insert("in:" + p.name).second) add_problem(problems, "duplicate input port '" + p.name + "'");
  }
  for (const auto& p : outputs) {
    if (p.name.empty() || p.type.empty()) add_problem(problems, "output port without name or type");
    if (p.optional) add_problem(problems, "output port '" + p.name + "' marked optional");
    if (!names.insert("out:" + p.name).second) add_problem(problems, "duplicate output port '" + p.name + "'");
  }
}

void param_problems(const std::vector<ParamSpec>& params, Problems& problems) {
  std::set<std::string> names;
  for (const auto& p : params) {
    if (!names.insert(p.name).second) add_problem(problems, "duplicate parameter '" + p.name + "'");
    const std::string bad = check_param_value(p, p.default_value);
    if (!bad.empty()) add_problem(problems, "default of parameter '" + p.name + "': " + bad);
  }
}

std::string descriptor_problems(const NodeDescriptor& d) {
  Problems problems;
  if (d.type.empty()) add_problem(problems, "empty type");
  if (d.impl.empty()) add_problem(problems, "empty impl");
  if (d.impl.find('/') != std::string::npos) add_problem(problems, "impl contains '/'");
  if (!d.create) add_problem(problems, "no create function");
  if (d.concurrency < 0) add_problem(problems, "negative concurrency");
  port_problems(d.inputs, d.outputs, problems);
  param_problems(d.params, problems);
  return problems;
}

const PortSpec* find_port(const std::vector<PortSpec>& ports, const std::string& name) {
  for (const auto& p : ports)
    if (p.name == name) return &p;
  return nullptr;
}

// Every way the implementation's ports differ from its type's, or empty.
std::string contract_differences(const std::string& direction, const std::vector<PortSpec>& of_type,
                                 const std::vector<PortSpec>& of_impl) {
  Problems problems;
  for (const auto& t : of_type) {
    const PortSpec* i = find_port(of_impl, t.name);
    if (i == nullptr) add_problem(problems, direction + " '" + t.name + "' (" + t.type + ") is missing");
    else if (i->type != t.type)
      add_problem(problems, direction + " '" + t.name + "' is " + i->type + ", the type declares " + t.type);
  }
  for (const auto& i : of_impl)
    if (find_port(of_type, i.name) == nullptr)
      add_problem(problems, direction + " '" + i.name + "' (" + i.type + ") is not a port of the type");
  return problems;
}

std::string scope_name(Scope s) {
  switch (s) {
    case Scope::Global: return "global";
    case Scope::AfterTiles: return "after-tiles";
    case Scope::PerTile: break;
  }
  return "per-tile";
}

}  // namespace

void Registry::add_type(NodeType t) {
  Problems problems;
  if (t.type.empty()) add_problem(problems, "empty type");
  port_problems(t.inputs, t.outputs, problems);
  param_problems(t.params, problems);
  if (!problems.empty()) throw std::invalid_argument("node type " + t.type + ": " + problems);
  if (type(t.type) != nullptr) {
    const bool implicit = !impls(t.type).empty();
    throw std::invalid_argument("node type " + t.type + " is registered twice" +
                                (implicit ? " (an implementation registered before it already defined it)" : ""));
  }
  types_.push_back(std::move(t));
}

void Registry::add_impl(NodeImpl impl) {
  const std::string label = impl.type + "/" + impl.impl;
  const NodeType* t = type(impl.type);
  if (t == nullptr)
    throw std::invalid_argument("node " + label + ": node type '" + impl.type +
                                "' is not registered (register its contract with add_type first)");
  Problems problems;
  for (const auto& name : impl.required_inputs) {
    const PortSpec* port = find_port(t->inputs, name);
    if (port == nullptr) add_problem(problems, "required input '" + name + "' is not an input of the type");
    else if (!port->optional) add_problem(problems, "required input '" + name + "' is required by the type already");
  }
  for (const auto& p : impl.params)
    if (std::any_of(t->params.begin(), t->params.end(), [&](const ParamSpec& s) { return s.name == p.name; }))
      add_problem(problems, "parameter '" + p.name + "' is one the type shares; declare only the implementation's own");
  if (!problems.empty()) throw std::invalid_argument("node " + label + ": " + problems);

  NodeDescriptor d;
  d.type = impl.type;
  d.impl = std::move(impl.impl);
  d.version = impl.version;
  d.doc = std::move(impl.doc);
  d.scope = t->scope;
  d.inputs = t->inputs;
  for (auto& port : d.inputs)
    if (std::find(impl.required_inputs.begin(), impl.required_inputs.end(), port.name) != impl.required_inputs.end())
      port.optional = false;
  d.outputs = t->outputs;
  d.params = t->params;
  d.params.insert(d.params.end(), impl.params.begin(), impl.params.end());
  d.concurrency = impl.concurrency;
  d.default_impl = impl.default_impl;
  d.produced_on_first_rank = t->produced_on_first_rank;
  d.create = std::move(impl.create);
  add_merged(std::move(d));
}

void Registry::add(NodeDescriptor d) {
  const std::string label = d.type + "/" + d.impl;
  const NodeType* t = type(d.type);
  if (t == nullptr) {
    const std::string problems = descriptor_problems(d);
    if (!problems.empty()) throw std::invalid_argument("node descriptor " + label + ": " + problems);
    add_type(NodeType{d.type, {}, d.scope, d.inputs, d.outputs, {}, d.produced_on_first_rank});
    t = type(d.type);
  } else {
    Problems problems = contract_differences("input", t->inputs, d.inputs);
    const Problems outputs = contract_differences("output", t->outputs, d.outputs);
    if (!outputs.empty()) add_problem(problems, outputs);
    if (d.scope != t->scope)
      add_problem(problems, "scope is " + scope_name(d.scope) + ", the type's is " + scope_name(t->scope));
    if (!problems.empty())
      throw std::invalid_argument("node " + label + " does not fit the contract of node type " + d.type + ": " + problems);
  }
  // From here it is an implementation like any other: what it adds to the type's contract.
  NodeImpl impl;
  impl.type = d.type;
  impl.impl = std::move(d.impl);
  impl.version = d.version;
  impl.doc = std::move(d.doc);
  for (const auto& port : d.inputs) {
    const PortSpec* contract = find_port(t->inputs, port.name);
    if (!port.optional && contract != nullptr && contract->optional) impl.required_inputs.push_back(port.name);
  }
  impl.params = std::move(d.params);
  impl.concurrency = d.concurrency;
  impl.default_impl = d.default_impl;
  impl.create = std::move(d.create);
  add_impl(std::move(impl));
}

void Registry::add_merged(NodeDescriptor descriptor) {
  const std::string label = descriptor.type + "/" + descriptor.impl;
  const std::string problems = descriptor_problems(descriptor);
  if (!problems.empty()) throw std::invalid_argument("node descriptor " + label + ": " + problems);
  for (const auto& d : descriptors_) {
    if (d.type != descriptor.type) continue;
    if (d.impl == descriptor.impl) throw std::invalid_argument("node " + label + " is registered twice");
    if (d.default_impl && descriptor.default_impl)
      throw std::invalid_argument("node type " + descriptor.type + " has two default implementations: " + d.impl +
                                  " and " + descriptor.impl);
  }
  descriptors_.push_back(std::move(descriptor));
}

const NodeDescriptor* Registry::find(const std::string& type, const std::string& impl) const {
  const NodeDescriptor* only = nullptr;
  int count = 0;
  for (const auto& d : descriptors_) {
    if (d.type != type) continue;
    if (!impl.empty() && d.impl == impl) return &d;
    if (impl.empty() && d.default_impl) return &d;
    only = &d;
    ++count;
  }
  // A type with a single implementation needs no explicit default.
  return (impl.empty() && count == 1) ? only : nullptr;
}

const NodeType* Registry::type(const std::string& name) const {
  for (const auto& t : types_)
    if (t.type == name) return &t;
  return nullptr;
}

std::vector<std::string> Registry::types() const {
  std::set<std::string> names;
  for (const auto& d : descriptors_) names.insert(d.type);
  return {names.begin(), names.end()};
}

std::vector<const NodeDescriptor*> Registry::impls(const std::string& type) const {
  std::vector<const NodeDescriptor*> result;
  for (const auto& d : descriptors_)
    if (d.type == type) result.push_back(&d);
  std::stable_sort(result.begin(), result.end(), [](const NodeDescriptor* a, const NodeDescriptor* b) {
    if (a->default_impl != b->default_impl) return a->default_impl;
    return a->impl < b->impl;
  });
  return result;
}

std::vector<const ParamSpec*> Registry::own_params(const NodeDescriptor& descriptor) const {
  const NodeType* t = type(descriptor.type);
  std::vector<const ParamSpec*> own;
  for (const auto& p : descriptor.params)
    if (t == nullptr ||
        std::none_of(t->params.begin(), t->params.end(), [&](const ParamSpec& s) { return s.name == p.name; }))
      own.push_back(&p);
  return own;
}

std::vector<const PortSpec*> Registry::required_optional_inputs(const NodeDescriptor& descriptor) const {
  const NodeType* t = type(descriptor.type);
  std::vector<const PortSpec*> required;
  if (t == nullptr) return required;
  for (const auto& p : descriptor.inputs) {
    const PortSpec* in_type = find_port(t->inputs, p.name);
    if (!p.optional && in_type != nullptr && in_type->optional) required.push_back(&p);
  }
  return required;
}

}  // namespace utx::graph
