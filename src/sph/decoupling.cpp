#include "mpsph/sph/decoupling.hpp"

#include "mpsph/core/error.hpp"

namespace mpsph::sph {

ShockTest parse_shock_test(const std::string& name) {
  if (name == "abs") return ShockTest::Abs;
  if (name == "literal") return ShockTest::Literal;
  throw Error("DecouplingShockTest: unknown value '" + name + "' (expected abs or literal)");
}

EntropyDecoupling make_decoupling(ParticleStore& store, const DecouplingParams& p, double box_size,
                                  const ThermoOnRead* on_read) {
  if (!(p.alpha >= 1.0)) throw Error("decoupling: alpha = " + std::to_string(p.alpha) + " must be >= 1");
  return EntropyDecoupling(bind_gas(store), p.alpha, p.shock_test, box_size, on_read);
}

}  // namespace mpsph::sph
