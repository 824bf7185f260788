#pragma once
// The Simulation's calls into the SPH loops, with or without multiphase
// decoupling (DecouplingOn; physics.md §4). Off, the standard loops are
// called with no exclusion at all, so the standard path is unchanged.
// `on_read`: the gas's pressure, sound speed and Balsara factor are computed
// when first read (sph::ThermoOnRead); null: their columns are up to date.

#include <cstddef>
#include <span>

#include "mpsph/core/params.hpp"
#include "mpsph/core/particles.hpp"
#include "mpsph/sph/decoupling.hpp"
#include "mpsph/sph/density.hpp"
#include "mpsph/sph/forces.hpp"
#include "mpsph/sph/params.hpp"
#include "mpsph/sph/timestep.hpp"
#include "mpsph/tree/tree.hpp"

namespace mpsph::sim {

// DecouplingOn, DecouplingAlpha, DecouplingShockTest.
sph::DecouplingParams decoupling_params(const ParameterSet& params);

sph::DensityReport hydro_density(ParticleStore& store, const tree::Tree& tree, const sph::Params& p,
                                 std::span<const std::size_t> active, const sph::DecouplingParams& dec,
                                 double box_size, const sph::ThermoOnRead* on_read = nullptr);

sph::ForceReport hydro_forces(ParticleStore& store, const tree::Tree& tree, const sph::Params& p,
                              std::span<const std::size_t> active, sph::StepLengths dt_gas,
                              const sph::DecouplingParams& dec, double box_size,
                              sph::PairLists* pairs_out = nullptr, const sph::ThermoOnRead* on_read = nullptr);

// Saitoh & Makino limiter over the pairs that exchange forces (those of the
// force loop, `pairs`, when they serve `active`).
sph::LimiterResult hydro_limiter(ParticleStore& store, const tree::Tree& tree, std::span<const std::size_t> active,
                                 sph::StepLengths dt_gas, const sph::DecouplingParams& dec, double box_size,
                                 const sph::PairLists* pairs, sph::LimiterScratch* scratch,
                                 const sph::ThermoOnRead* on_read = nullptr);

}  // namespace mpsph::sim
