#include "graph/registry.h"

#include <algorithm>
#include <set>

namespace utx::graph {

namespace {

std::string descriptor_problems(const NodeDescriptor& d) {
  std::string problems;
  auto add = [&](const std::string& p) { problems += (problems.empty() ? "" : "; ") + p; };
  if (d.type.empty()) add("empty type");
  if (d.impl.empty()) add("empty impl");
  if (d.impl.find('/') != std::string::npos) add("impl contains '/'");
  if (!d.create) add("no create function");
  if (d.concurrency < 0) add("negative concurrency");
  std::set<std::string> names;
  for (const auto& p : d.inputs) {
    if (p.name.empty() || p.type.empty()) add("input port without name or type");
    if (!names.insert("in:" + p.name).second) add("duplicate input port '" + p.name + "'");
  }
  for (const auto& p : d.outputs) {
    if (p.name.empty() || p.type.empty()) add("output port without name or type");
    if (p.optional) add("output port '" + p.name + "' marked optional");
    if (!names.insert("out:" + p.name).second) add("duplicate output port '" + p.name + "'");
  }
  for (const auto& p : d.params) {
    if (!names.insert("param:" + p.name).second) add("duplicate parameter '" + p.name + "'");
    const std::string bad = check_param_value(p, p.default_value);
    if (!bad.empty()) add("default of parameter '" + p.name + "': " + bad);
  }
  return problems;
}

}  // namespace

void Registry::add(NodeDescriptor descriptor) {
  const std::string label = descriptor.type + "/" + descriptor.impl;
  const std::string problems = descriptor_problems(descriptor);
  if (!problems.empty()) throw std::invalid_argument("node descriptor " + label + ": " + problems);
  for (const auto& d : descriptors_) {
    if (d.type != descriptor.type) continue;
    if (d.impl == descriptor.impl) throw std::invalid_argument("node " + label + " is registered twice");
    if (d.default_impl && descriptor.default_impl)
      throw std::invalid_argument("node type " + descriptor.type + " has two default implementations: " + d.impl +
                                  " and " + descriptor.impl);
    if (d.scope != descriptor.scope)
      throw std::invalid_argument("node " + label + ": scope differs from " + d.type + "/" + d.impl);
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

}  // namespace utx::graph
