#pragma once
// The physics modules a run may use and the parameter table they feed.
// The standard catalogue lists every module kind of mpsph, in the order of
// physics.md §11; a test may extend a copy with its own kind (one line).

#include <vector>

#include "mpsph/core/module.hpp"
#include "mpsph/core/params.hpp"

namespace mpsph::sim {

class ModuleCatalog {
 public:
  ModuleCatalog& add(ModuleKind kind);
  const std::vector<ModuleKind>& kinds() const { return kinds_; }

 private:
  std::vector<ModuleKind> kinds_;
};

// cooling, ... (src/sim/modules.cpp).
const ModuleCatalog& standard_modules();

// Every key: the Simulation's own (src/sim/parameter_table.cpp), then each
// module kind's, in catalogue order.
ParameterRegistry build_parameter_registry(const ModuleCatalog& modules);

}  // namespace mpsph::sim
