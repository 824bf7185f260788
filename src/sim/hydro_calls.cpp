#include "mpsph/sim/hydro_calls.hpp"

namespace mpsph::sim {

sph::DecouplingParams decoupling_params(const ParameterSet& params) {
  sph::DecouplingParams d;
  d.on = params.get_bool("DecouplingOn");
  d.alpha = params.get_double("DecouplingAlpha");
  d.shock_test = sph::parse_shock_test(params.get_string("DecouplingShockTest"));
  return d;
}

sph::DensityReport hydro_density(ParticleStore& store, const tree::Tree& tree, const sph::Params& p,
                                 std::span<const std::size_t> active, const sph::DecouplingParams& dec,
                                 double box_size, const sph::ThermoOnRead* on_read) {
  if (!dec.on) return sph::compute_density(store, tree, p, active);
  return sph::compute_density(store, tree, p, active, sph::make_decoupling(store, dec, box_size, on_read));
}

sph::ForceReport hydro_forces(ParticleStore& store, const tree::Tree& tree, const sph::Params& p,
                              std::span<const std::size_t> active, sph::StepLengths dt_gas,
                              const sph::DecouplingParams& dec, double box_size, sph::PairLists* pairs_out,
                              const sph::ThermoOnRead* on_read) {
  if (!dec.on) return sph::compute_forces(store, tree, p, active, dt_gas, sph::NoExclusion{}, pairs_out, on_read);
  return sph::compute_forces(store, tree, p, active, dt_gas, sph::make_decoupling(store, dec, box_size, on_read),
                             pairs_out, on_read);
}

sph::LimiterResult hydro_limiter(ParticleStore& store, const tree::Tree& tree, std::span<const std::size_t> active,
                                 sph::StepLengths dt_gas, const sph::DecouplingParams& dec, double box_size,
                                 const sph::PairLists* pairs, sph::LimiterScratch* scratch,
                                 const sph::ThermoOnRead* on_read) {
  if (!dec.on) return sph::limit_timesteps(store, tree, active, dt_gas, 4.0, sph::NoExclusion{}, pairs, scratch);
  return sph::limit_timesteps(store, tree, active, dt_gas, 4.0, sph::make_decoupling(store, dec, box_size, on_read),
                              pairs, scratch);
}

}  // namespace mpsph::sim
