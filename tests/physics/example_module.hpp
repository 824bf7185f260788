#pragma once
// The do-nothing module of docs/architecture.md's "How to add a module":
// everything a module declares, in one file. It tags every gas particle with
// a column that appears in snapshots and adds one energy.txt column; it does
// nothing at any point of the step. A run uses it after one line:
//   sim::ModuleCatalog modules = sim::standard_modules();
//   modules.add(example::module_kind());

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "mpsph/core/module.hpp"

namespace mpsph::example {

class ExampleModule final : public Module {
 public:
  explicit ExampleModule(const ModuleSetup& s) : tag_(s.params.get_double("ExampleTag")) {
    auto& col = s.particles.add<double>("ExampleTag", Family::Gas);
    std::fill(col.begin(), col.end(), tag_);
  }
  std::string name() const override { return "example"; }
  std::pair<std::string, std::string> config() const override { return {"EXAMPLE", "tag"}; }
  std::string summary() const override { return "example: tags gas with " + std::to_string(tag_); }
  std::vector<OutputField> output_fields() const override {
    return {{"ExampleTag", Family::Gas, 1u, MemType::Double, DiskType::F64, 0, 0, 0, 0, 0, UnitKind::None,
             "dimensionless", "the example module's tag", "example"}};
  }
  std::vector<LogColumn> energy_columns() const override {
    return {{"example_zero", "energy", [] { return 0.0; }}};
  }

 private:
  double tag_;
};

inline void declare(ParameterRegistry& r) {
  r.add(param::flag("ExampleOn", "0", "the do-nothing example module (tests only)", "example"));
  r.add(param::dbl("ExampleTag", std::string("7"), -1e300, 1e300, "", "value of the ExampleTag column", "example"));
}

inline std::unique_ptr<Module> create(const ModuleSetup& s) {
  if (!s.params.get_bool("ExampleOn")) return nullptr;
  return std::make_unique<ExampleModule>(s);
}

inline ModuleKind module_kind() { return {"example", &declare, &create}; }

}  // namespace mpsph::example
