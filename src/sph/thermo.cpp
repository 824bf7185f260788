#include "mpsph/sph/thermo.hpp"

#include <numeric>
#include <sstream>

#include "mpsph/core/error.hpp"
#include "mpsph/sph/gas_state.hpp"

namespace mpsph::sph {

namespace {
[[noreturn]] void bad_value(const GasState& g, std::size_t i, const char* what, double v) {
  std::ostringstream s;
  s.precision(9);
  s << "SPH: " << describe_gas_particle(g, i) << " has " << what << " = " << v
    << " (must be positive and finite)";
  throw Error(s.str());
}
bool positive_finite(double x) { return x > 0.0 && std::isfinite(x); }
}  // namespace

GasThermo thermodynamics_of(const GasState& g, const Params& p, std::size_t i) {
  if (!positive_finite(g.rho[i])) bad_value(g, i, "density", g.rho[i]);
  if (!positive_finite(g.entropy[i])) bad_value(g, i, "entropy A", g.entropy[i]);
  GasThermo t;
  t.pressure = pressure_from_entropy(g.entropy[i], g.rho[i], p.gamma);
  t.sound = std::sqrt(p.gamma * t.pressure / g.rho[i]);
  t.u = u_from_entropy(g.entropy[i], g.rho[i], p.gamma);
  t.balsara = balsara_factor(g.div_v[i], g.curl_v[i], t.sound, g.hsml[i], p.balsara_eps);
  return t;
}

void update_thermodynamics(ParticleStore& store, const Params& p, std::span<const std::size_t> gas,
                           const ThermoOnRead* on_read) {
  const GasState g = on_read ? on_read->gas() : bind_gas(store);  // (one binding per call is not free)
  for (const std::size_t i : gas) {
    store_thermodynamics(g, i, thermodynamics_of(g, p, i));
    if (on_read) on_read->mark(i);
  }
}

ThermoOnRead::ThermoOnRead(ParticleStore& store, const Params& p, std::uint32_t epoch)
    : g_(bind_gas(store)), p_(p), stamp_(store.add<std::uint32_t>(field::thermo_epoch, Family::Gas).data()) {
  set_epoch(epoch);
}

void ThermoOnRead::compute_claimed(std::size_t j, std::uint32_t before) const {
  const std::atomic_ref<std::uint32_t> stamp(stamp_[j]);
  try {
    store_thermodynamics(g_, j, thermodynamics_of(g_, p_, j));
  } catch (...) {
    stamp.store(before, std::memory_order_release);
    throw;
  }
  stamp.store(epoch_, std::memory_order_release);
}

void ThermoOnRead::set_epoch(std::uint32_t epoch) {
  if (epoch == 0 || epoch == kComputing)
    throw Error("SPH: thermodynamics epoch " + std::to_string(epoch) + " is reserved");
  epoch_ = epoch;
}

void entropy_from_internal_energy(ParticleStore& store, const Params& p, std::span<const std::size_t> gas) {
  const GasState g = bind_gas(store);
  for (const std::size_t i : gas) {
    if (!positive_finite(g.u[i])) bad_value(g, i, "internal energy u", g.u[i]);
    if (!positive_finite(g.rho[i])) bad_value(g, i, "density", g.rho[i]);
    g.entropy[i] = entropy_from_u(g.u[i], g.rho[i], p.gamma);
  }
  update_thermodynamics(store, p, gas);
}

std::vector<std::size_t> all_gas(const ParticleStore& store) {
  std::vector<std::size_t> v(store.n_gas());
  std::iota(v.begin(), v.end(), std::size_t{0});
  return v;
}

}  // namespace mpsph::sph
