#include "ic_writer.hpp"

#include "mpsph/core/error.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::ics {

void to_store(const ICParticles& ic, ParticleStore& store) {
  std::array<std::size_t, kNumTypes> n{};
  for (int t = 0; t < kNumTypes; ++t) {
    const TypeParticles& p = ic.types[t];
    n[t] = p.size();
    if (p.vel.size() != n[t] || p.mass.size() != n[t] || p.ids.size() != n[t])
      throw Error("IC model: type " + std::to_string(t) + " has inconsistent array lengths");
    if (t == 0 && p.u.size() != n[t]) throw Error("IC model: gas needs one internal energy per particle");
  }
  store.reset(n);
  double* u = n[0] ? store.add<double>("InternalEnergy", Family::Gas).data() : nullptr;
  std::size_t i = 0;
  for (int t = 0; t < kNumTypes; ++t) {
    const TypeParticles& p = ic.types[t];
    for (std::size_t k = 0; k < p.size(); ++k, ++i) {
      store.pos()[i] = p.pos[k];
      store.vel()[i] = p.vel[k];
      store.mass()[i] = p.mass[k];
      store.id()[i] = p.ids[k];
      if (t == 0) u[k] = p.u[k];
    }
  }
}

void write_ic(const std::filesystem::path& path, const ICParticles& ic, const Units& units) {
  ParticleStore store;
  to_store(ic, store);
  io::validate_particles(store, path.string());
  io::SnapshotInfo info;
  info.units = units;
  info.box_size = ic.box_size;
  info.model_attributes = ic.attributes;
  io::write_snapshot(path, store, info);
}

}  // namespace mpsph::ics
