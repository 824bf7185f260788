#include "mpsph/sim/modules.hpp"

#include "mpsph/chemistry/module.hpp"
#include "mpsph/cooling/module.hpp"
#include "mpsph/feedback/module.hpp"
#include "mpsph/starform/module.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/sim/parameter_table.hpp"

namespace mpsph::sim {

ModuleCatalog& ModuleCatalog::add(ModuleKind kind) {
  for (const ModuleKind& k : kinds_)
    if (k.name == kind.name) throw Error("module kind '" + kind.name + "' added twice");
  kinds_.push_back(std::move(kind));
  return *this;
}

const ModuleCatalog& standard_modules() {
  static const ModuleCatalog catalog = [] {
    ModuleCatalog c;
    c.add(cooling::module_kind());
    c.add(starform::module_kind());
    c.add(chemistry::module_kind());
    c.add(feedback::module_kind());
    return c;
  }();
  return catalog;
}

ParameterRegistry build_parameter_registry(const ModuleCatalog& modules) {
  ParameterRegistry r;
  declare_simulation_parameters(r);
  for (const ModuleKind& k : modules.kinds()) k.declare(r);
  return r;
}

const ParameterRegistry& parameter_registry() {
  static const ParameterRegistry reg = build_parameter_registry(standard_modules());
  return reg;
}

}  // namespace mpsph::sim
