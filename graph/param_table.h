#pragma once
// Parameters bound to the fields of an algorithm's Options struct, so each is declared once in
// code: the default is the field's default member initialiser, and the table gives the ParamSpecs
// (for validation, listings and docs), the Params -> Options mapping and the range check of
// Options built in code.
//
//   struct BlurOptions { double sigma = 1.0; int passes = 2; };
//   const auto table = graph::ParamTable<BlurOptions>()
//       .real("sigma", &BlurOptions::sigma, 0.0, 10.0, "Gaussian sigma, pixels")
//       .integer("passes", &BlurOptions::passes, 1, 8, "blur passes");
//   descriptor.params = table.specs();
//   BlurOptions options = table.read(params);  // inside create

#include <concepts>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "graph/param.h"

namespace utx::graph {

template <class Options>
class ParamTable {
 public:
  template <std::floating_point Field>
  ParamTable& real(std::string name, Field Options::*field, std::optional<double> min, std::optional<double> max,
                   std::string doc) {
    const Options defaults{};
    ParamSpec spec = ParamSpec::real(name, static_cast<double>(defaults.*field), min, max, std::move(doc));
    return bind(std::move(spec), [field, name](const Params& p, Options& o) { o.*field = static_cast<Field>(p.get_float(name)); },
                [field](const Options& o) { return nlohmann::json(static_cast<double>(o.*field)); });
  }

  template <std::integral Field>
    requires(!std::same_as<Field, bool>)
  ParamTable& integer(std::string name, Field Options::*field, std::optional<double> min, std::optional<double> max,
                      std::string doc) {
    const Options defaults{};
    ParamSpec spec = ParamSpec::integer(name, static_cast<std::int64_t>(defaults.*field), min, max, std::move(doc));
    return bind(std::move(spec), [field, name](const Params& p, Options& o) { o.*field = static_cast<Field>(p.get_int(name)); },
                [field](const Options& o) { return nlohmann::json(static_cast<std::int64_t>(o.*field)); });
  }

  ParamTable& boolean(std::string name, bool Options::*field, std::string doc) {
    const Options defaults{};
    ParamSpec spec = ParamSpec::boolean(name, defaults.*field, std::move(doc));
    return bind(std::move(spec), [field, name](const Params& p, Options& o) { o.*field = p.get_bool(name); },
                [field](const Options& o) { return nlohmann::json(o.*field); });
  }

  // An enum field chosen by name; the default is the name of the field's initial value.
  template <class Field>
  ParamTable& choice(std::string name, Field Options::*field, std::vector<std::pair<std::string, Field>> choices,
                     std::string doc) {
    const Options defaults{};
    std::vector<std::string> names;
    const std::string* default_name = nullptr;
    for (const auto& [choice_name, value] : choices) {
      names.push_back(choice_name);
      if (value == defaults.*field && default_name == nullptr) default_name = &choice_name;
    }
    if (default_name == nullptr)
      throw std::logic_error("parameter '" + name + "': the field's default value is none of its choices");
    ParamSpec spec = ParamSpec::choice(name, *default_name, std::move(names), std::move(doc));
    auto assign = [field, name, choices](const Params& p, Options& o) {
      const std::string chosen = p.get_string(name);
      for (const auto& [choice_name, value] : choices)
        if (choice_name == chosen) o.*field = value;
    };
    auto value_of = [field, choices](const Options& o) {
      for (const auto& [choice_name, value] : choices)
        if (value == o.*field) return nlohmann::json(choice_name);
      return nlohmann::json();  // not a choice: check() reports it
    };
    return bind(std::move(spec), std::move(assign), std::move(value_of));
  }

  // Marks the parameter declared last as one that does not change the node's result.
  ParamTable& not_affecting_result() {
    specs_.back().not_affecting_result();
    return *this;
  }

  const std::vector<ParamSpec>& specs() const { return specs_; }

  // Options{} with every bound field set from `params` (validated against specs()).
  Options read(const Params& params) const {
    Options options{};
    for (const auto& f : fields_) f.assign(params, options);
    return options;
  }

  // The checks the pipeline validator applies, for Options built in code: empty, or
  // "NAME must be <= 64 (got 100)" for the first field outside its declared range or choices.
  std::string check(const Options& options) const {
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      const nlohmann::json value = fields_[i].value_of(options);
      if (value.is_null()) return specs_[i].name + " holds a value that is none of its choices";
      const std::string problem = check_param_value(specs_[i], value);
      if (!problem.empty()) return specs_[i].name + " " + problem + " (got " + value.dump() + ")";
    }
    return {};
  }

  // The field's value as the parameter's JSON value.
  nlohmann::json value_of(const Options& options, const std::string& name) const {
    for (std::size_t i = 0; i < fields_.size(); ++i)
      if (specs_[i].name == name) return fields_[i].value_of(options);
    throw std::logic_error("parameter '" + name + "' is not in the table");
  }

 private:
  struct Field {
    std::function<void(const Params&, Options&)> assign;
    std::function<nlohmann::json(const Options&)> value_of;
  };

  ParamTable& bind(ParamSpec spec, std::function<void(const Params&, Options&)> assign,
                   std::function<nlohmann::json(const Options&)> value_of) {
    for (const auto& s : specs_)
      if (s.name == spec.name) throw std::logic_error("parameter '" + spec.name + "' is declared twice");
    specs_.push_back(std::move(spec));
    fields_.push_back({std::move(assign), std::move(value_of)});
    return *this;
  }

  std::vector<ParamSpec> specs_;
  std::vector<Field> fields_;
};

// The specs of several tables (or a table and hand-written specs) in order.
inline std::vector<ParamSpec> concat_params(std::vector<ParamSpec> first, const std::vector<ParamSpec>& second) {
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

}  // namespace utx::graph
