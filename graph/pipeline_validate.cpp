// validate_pipeline: every check that needs the registry, all problems collected in one pass.
#include <algorithm>
#include <map>
#include <set>

#include "graph/edit_distance.h"
#include "graph/json_location.h"
#include "graph/node_checks.h"
#include "graph/pipeline.h"

namespace utx::graph {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& i : items) text += (text.empty() ? "" : ", ") + i;
  return text;
}

std::string node_pointer(const std::string& name) { return pointer_append("/nodes", name); }

class Validator {
 public:
  Validator(const PipelineDocument& doc, const Registry& registry, const RunSources& sources,
            const std::vector<ParamOverride>& overrides, const std::map<std::string, std::string>& impl_set_at,
            Diagnostics& diagnostics)
      : doc_(doc),
        registry_(registry),
        sources_(sources),
        overrides_(overrides),
        impl_set_at_(impl_set_at),
        diag_(diagnostics) {}

  std::optional<Pipeline> run() {
    const std::size_t errors_before = diag_.size();
    for (const auto& [name, _] : doc_.nodes) node_names_.push_back(name);
    for (const auto& [name, node] : doc_.nodes) resolve_descriptor(name, node);
    check_overrides_name_nodes();
    std::map<std::string, PipelineNode> nodes;
    for (const auto& [name, node] : doc_.nodes) {
      PipelineNode planned;
      planned.name = name;
      planned.descriptor = descriptors_[name];
      check_name(name);
      if (planned.descriptor != nullptr) planned.params = resolve_params(name, node, *planned.descriptor);
      planned.inputs = resolve_inputs(name, node, planned.descriptor);
      nodes.emplace(name, std::move(planned));
    }
    std::vector<std::string> order = dependency_order(nodes);
    if (diag_.size() != errors_before) return std::nullopt;
    // A node without a type was reported while parsing, so no new problem appeared here; it still
    // leaves nothing to execute.
    for (const auto& [name, node] : nodes)
      if (node.descriptor == nullptr) return std::nullopt;
    Pipeline pipeline;
    pipeline.name = doc_.name;
    pipeline.on_error = doc_.on_error;
    pipeline.max_tiles_in_flight = doc_.max_tiles_in_flight;
    pipeline.sources = sources_;
    pipeline.notes = std::move(notes_);
    for (const auto& name : order) pipeline.nodes.push_back(std::move(nodes.at(name)));
    return pipeline;
  }

 private:
  void resolve_descriptor(const std::string& name, const PipelineNodeDoc& node) {
    descriptors_[name] = nullptr;
    if (node.type.empty()) return;  // reported while parsing
    const auto impls = registry_.impls(node.type);
    if (impls.empty()) {
      const auto types = registry_.types();
      diag_.error(DiagnosticKind::UnknownType, pointer_append(node_pointer(name), "type"), "unknown node type '" + node.type + "'" +
                                                                  suggestions_.did_you_mean(node.type, types) +
                                                                  "; registered types: " + join(types));
      return;
    }
    const NodeDescriptor* d = registry_.find(node.type, node.impl);
    if (d != nullptr) {
      descriptors_[name] = d;
      return;
    }
    std::vector<std::string> impl_names;
    for (const auto* i : impls) impl_names.push_back(i->impl + (i->default_impl ? " (default)" : ""));
    if (node.impl.empty()) {
      diag_.error(DiagnosticKind::UnknownImpl, node_pointer(name), "node type '" + node.type +
                                          "' has no default implementation; choose an 'impl': " + join(impl_names));
    } else {
      std::vector<std::string> plain;
      for (const auto* i : impls) plain.push_back(i->impl);
      const auto set_at = impl_set_at_.find(name);
      diag_.error(DiagnosticKind::UnknownImpl,
                  set_at != impl_set_at_.end() ? set_at->second : pointer_append(node_pointer(name), "impl"),
                  "unknown impl '" + node.impl + "' of node type '" + node.type + "'" +
                      suggestions_.did_you_mean(node.impl, plain) +
                      "; registered: " + join(impl_names));
    }
  }

  void check_name(const std::string& name) {
    if (name.empty() || name.find('.') != std::string::npos)
      diag_.error(DiagnosticKind::Structure, node_pointer(name), "node name '" + name + "' must be non-empty and contain no '.'");
    for (const auto& s : sources_)
      if (s.name == name) diag_.error(DiagnosticKind::Structure, node_pointer(name), "node name '" + name + "' is also the name of a run source");
  }

  void check_overrides_name_nodes() {
    for (const auto& o : overrides_)
      if (!doc_.nodes.contains(o.node))
        diag_.error(DiagnosticKind::UnknownNode, o.location(), "unknown node '" + o.node + "'" + suggestions_.did_you_mean(o.node, node_names_));
  }

  Params resolve_params(const std::string& name, const PipelineNodeDoc& node, const NodeDescriptor& d) {
    // Each value remembers where it was written, so an override's problem points at --set.
    std::map<std::string, GivenParam> given;
    const std::string params_pointer = pointer_append(node_pointer(name), "params");
    for (const auto& [key, value] : node.params.items()) {
      if (const std::string sibling = sibling_impl_with_param(d, key); !sibling.empty()) {
        notes_.push_back(pointer_append(params_pointer, key) + ": parameter '" + key + "' is " + d.type + "/" + sibling +
                         "'s; " + d.type + "/" + d.impl + " does not take it, so it is left out");
        continue;
      }
      given[key] = {value, pointer_append(params_pointer, key)};
    }
    for (const auto& o : overrides_)
      if (o.node == name) given[o.param] = {o.value, o.location()};
    return graph::resolve_params(d, given, suggestions_, diag_);
  }

  // A parameter written in the file for one implementation stays valid when another is chosen
  // (--set NODE.impl=NAME, or an extending pipeline), so that swapping needs no other edit; the
  // name of an implementation of the same type that declares it, empty when `descriptor`
  // declares it itself or no implementation does (then it is a mistake, reported as unknown).
  std::string sibling_impl_with_param(const NodeDescriptor& descriptor, const std::string& param) const {
    const auto declares = [&](const NodeDescriptor& d) {
      return std::any_of(d.params.begin(), d.params.end(), [&](const ParamSpec& p) { return p.name == param; });
    };
    if (declares(descriptor)) return {};
    for (const NodeDescriptor* other : registry_.impls(descriptor.type))
      if (other != &descriptor && declares(*other)) return other->impl;
    return {};
  }

  std::map<std::string, Connection> resolve_inputs(const std::string& name, const PipelineNodeDoc& node,
                                                   const NodeDescriptor* d) {
    std::map<std::string, Connection> inputs;
    const std::string inputs_pointer = pointer_append(node_pointer(name), "inputs");
    for (const auto& [port, text] : node.inputs) {
      const std::string at = pointer_append(inputs_pointer, port);
      const PortSpec* spec = nullptr;
      if (d != nullptr) {
        spec = find_input_port(*d, port, at, suggestions_, diag_);
        if (spec == nullptr) continue;
      }
      auto connection = resolve_connection(text, at);
      if (!connection) continue;
      if (connection->second) {  // unknown when the producer's type is itself unknown
        const auto& [type, scope] = *connection->second;
        if (spec != nullptr && type != spec->type)
          diag_.error(DiagnosticKind::PortTypeMismatch, at, "port type mismatch: input '" + port + "' expects " + spec->type + " but '" + text +
                              "' is " + type);
        if (d != nullptr && d->scope == Scope::Global && scope == Scope::PerTile)
          diag_.error(DiagnosticKind::ScopeMismatch, at, "global node '" + name + "' is fed by the per-tile output '" + text +
                              "' (global nodes run once, before any tile)");
        if (d != nullptr && d->scope == Scope::AfterTiles && scope == Scope::PerTile)
          diag_.error(DiagnosticKind::ScopeMismatch, at, "after-tiles node '" + name + "' is fed by the per-tile '" + text +
                              "' (it runs once, after the tiles: it reads their results from the output folder)");
        if (d != nullptr && d->scope != Scope::AfterTiles && scope == Scope::AfterTiles)
          diag_.error(DiagnosticKind::ScopeMismatch, at, "node '" + name + "' is fed by '" + text +
                              "', which runs after the tiles (only after-tiles nodes may read it)");
      }
      inputs[port] = connection->first;
    }
    if (d != nullptr) {
      std::set<std::string> connected;
      for (const auto& [port, _] : node.inputs) connected.insert(port);
      check_required_inputs(*d, connected, inputs_pointer, diag_);
    }
    return inputs;
  }

  using Produced = std::pair<std::string, Scope>;  // type name and scope of what a connection yields
  std::optional<std::pair<Connection, std::optional<Produced>>> resolve_connection(const std::string& text,
                                                                                   const std::string& at) {
    const auto dot = text.find('.');
    if (dot == std::string::npos) {
      std::vector<std::string> names;
      for (const auto& s : sources_) {
        names.push_back(s.name);
        if (s.name == text) return std::pair{Connection{true, text, {}}, std::optional<Produced>{{s.type, s.scope}}};
      }
      const std::string hint = doc_.nodes.contains(text) ? "; '" + text + "' is a node: write '" + text + ".PORT'"
                                                         : suggestions_.did_you_mean(text, names);
      diag_.error(DiagnosticKind::UnknownSource, at, "unknown run source '" + text + "'" + hint + "; sources: " + join(names));
      return std::nullopt;
    }
    const std::string node = text.substr(0, dot);
    const std::string port = text.substr(dot + 1);
    if (!doc_.nodes.contains(node)) {
      diag_.error(DiagnosticKind::UnknownNode, at, "connection to unknown node '" + node + "'" + suggestions_.did_you_mean(node, node_names_));
      return std::nullopt;
    }
    const NodeDescriptor* producer = descriptors_.at(node);
    if (producer == nullptr) return std::pair{Connection{false, node, port}, std::optional<Produced>{}};
    std::vector<std::string> outputs;
    for (const auto& p : producer->outputs) {
      outputs.push_back(p.name);
      if (p.name == port)
        return std::pair{Connection{false, node, port}, std::optional<Produced>{{p.type, producer->scope}}};
    }
    diag_.error(DiagnosticKind::UnknownPort, at, "node '" + node + "' (" + producer->type + ") has no output port '" + port + "'" +
                        suggestions_.did_you_mean(port, outputs) + "; outputs: " + join(outputs));
    return std::nullopt;
  }

  // Kahn's algorithm, smallest name first so the order does not depend on the file's layout.
  std::vector<std::string> dependency_order(const std::map<std::string, PipelineNode>& nodes) {
    std::map<std::string, std::set<std::string>> waits_for;
    std::map<std::string, std::set<std::string>> feeds;
    for (const auto& [name, node] : nodes) {
      waits_for[name];
      for (const auto& [port, c] : node.inputs)
        if (!c.from_source && nodes.contains(c.node)) {
          waits_for[name].insert(c.node);
          feeds[c.node].insert(name);
        }
    }
    std::set<std::string> ready;
    for (const auto& [name, deps] : waits_for)
      if (deps.empty()) ready.insert(name);
    std::vector<std::string> order;
    auto remaining = waits_for;
    while (!ready.empty()) {
      const std::string next = *ready.begin();
      ready.erase(ready.begin());
      order.push_back(next);
      remaining.erase(next);
      for (const auto& consumer : feeds[next]) {
        auto& deps = remaining.at(consumer);
        deps.erase(next);
        if (deps.empty()) ready.insert(consumer);
      }
    }
    if (!remaining.empty()) report_cycle(remaining);
    return order;
  }

  void report_cycle(const std::map<std::string, std::set<std::string>>& remaining) {
    // Every remaining node waits for another remaining one: walking "waits for" must repeat.
    std::vector<std::string> path{remaining.begin()->first};
    std::set<std::string> seen{path.back()};
    while (true) {
      const std::string next = *remaining.at(path.back()).begin();
      if (seen.contains(next)) {
        std::vector<std::string> cycle(std::find(path.begin(), path.end(), next), path.end());
        std::string text;
        for (auto it = cycle.rbegin(); it != cycle.rend(); ++it) text += *it + " -> ";
        diag_.error(DiagnosticKind::Cycle, pointer_append(node_pointer(cycle.front()), "inputs"), "cycle: " + text + cycle.back());
        return;
      }
      seen.insert(next);
      path.push_back(next);
    }
  }

  const PipelineDocument& doc_;
  const Registry& registry_;
  const RunSources& sources_;
  const std::vector<ParamOverride>& overrides_;
  const std::map<std::string, std::string>& impl_set_at_;  // node -> "--set NODE.impl" where given so
  Diagnostics& diag_;
  std::vector<std::string> notes_;
  std::vector<std::string> node_names_;
  std::map<std::string, const NodeDescriptor*> descriptors_;
  SuggestionBudget suggestions_;
};

}  // namespace

std::optional<Pipeline> validate_pipeline(const PipelineDocument& document, const Registry& registry,
                                          const RunSources& sources, const std::vector<ParamOverride>& overrides,
                                          Diagnostics& diagnostics) {
  // `--set NODE.impl=NAME` chooses the implementation before anything is resolved; every other
  // override is a parameter.
  PipelineDocument doc = document;
  std::vector<ParamOverride> param_overrides;
  std::map<std::string, std::string> impl_set_at;
  for (const ParamOverride& o : overrides) {
    if (o.param != "impl" || !doc.nodes.contains(o.node)) {
      param_overrides.push_back(o);
      continue;
    }
    if (!o.value.is_string() || o.value.get_ref<const std::string&>().empty()) {
      diagnostics.error(DiagnosticKind::Structure, o.location(), "an implementation is a name: --set " + o.node + ".impl=NAME");
      continue;
    }
    doc.nodes[o.node].impl = o.value.get<std::string>();
    impl_set_at[o.node] = o.location();
  }
  return Validator(doc, registry, sources, param_overrides, impl_set_at, diagnostics).run();
}

}  // namespace utx::graph
