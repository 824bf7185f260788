#pragma once
// The one table of run-time parameters. Every key is declared once, by the
// Simulation (here) or by the module that owns it; parsing, validation,
// parameters-usedvalues, the snapshots' /Parameters group and
// docs/parameters.md all come from the assembled table.

#include "mpsph/core/params.hpp"

namespace mpsph::sim {

// The keys of the Simulation itself (files, time, units, gravity, SPH,
// decoupling); the modules declare theirs (sim/modules.hpp).
void declare_simulation_parameters(ParameterRegistry& r);

// The full table of mpsph: the Simulation's keys and every standard module's.
const ParameterRegistry& parameter_registry();

}  // namespace mpsph::sim
