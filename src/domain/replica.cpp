#include "mpsph/domain/replica.hpp"

#include <mpi.h>

#include <cstring>

#include "mpsph/core/error.hpp"
#include "mpsph/domain/collectives.hpp"
#include "mpsph/domain/exchange.hpp"

namespace mpsph::domain {

namespace {
std::array<std::size_t, kNumTypes> type_begins(const std::array<std::size_t, kNumTypes>& counts) {
  std::array<std::size_t, kNumTypes> b{};
  for (int t = 1; t < kNumTypes; ++t) b[t] = b[t - 1] + counts[t - 1];
  return b;
}
}  // namespace

void Replica::assemble(const ParticleStore& local, ParticleStore& world, const Comm& comm) {
  const int P = comm.size();
  std::vector<std::uint64_t> counts(std::size_t(P) * kNumTypes, 0);
  for (int t = 0; t < kNumTypes; ++t) counts[std::size_t(comm.rank()) * kNumTypes + std::size_t(t)] = local.count(t);
  comm.sum_in_place(counts);
  collect_particles(local, world, comm, true);
  count_ = local.counts();
  local_begin_ = type_begins(local.counts());
  const auto wb = type_begins(world.counts());
  for (int t = 0; t < kNumTypes; ++t) {
    std::size_t before = 0;
    for (int r = 0; r < comm.rank(); ++r) before += counts[std::size_t(r) * kNumTypes + std::size_t(t)];
    world_begin_[t] = wb[t] + before;
  }
}

std::size_t Replica::world_index(std::size_t i) const {
  for (int t = kNumTypes - 1; t >= 0; --t)
    if (count_[t] && i >= local_begin_[t]) return world_begin_[t] + (i - local_begin_[t]);
  throw Error("replica: local index " + std::to_string(i) + " is not in the replica");
}

std::vector<std::size_t> Replica::to_world(std::span<const std::size_t> local) const {
  std::vector<std::size_t> w(local.size());
  for (std::size_t k = 0; k < local.size(); ++k) w[k] = world_index(local[k]);
  return w;
}

std::optional<std::size_t> Replica::local_index(std::size_t w) const {
  for (int t = 0; t < kNumTypes; ++t)
    if (w >= world_begin_[t] && w < world_begin_[t] + count_[t]) return local_begin_[t] + (w - world_begin_[t]);
  return std::nullopt;
}

void Replica::share(const ParticleStore& src, std::span<const std::size_t> which, std::span<const std::size_t> where,
                    ParticleStore& world, const Comm& comm) const {
  if (which.size() != where.size()) throw Error("replica share: index lists differ in length");
  std::size_t bytes = 0;
  for (std::size_t i : which) bytes += src.packed_size(src.type()[i]);
  std::vector<std::byte> sbuf(bytes);
  std::byte* out = sbuf.data();
  for (std::size_t i : which) {
    src.pack(i, out);
    out += src.packed_size(src.type()[i]);
  }
  const std::vector<std::uint64_t> sidx(where.begin(), where.end());
  const auto ridx_bytes = gather_bytes(std::as_bytes(std::span(sidx)), comm, true);
  const auto rbuf = gather_bytes(sbuf, comm, true);
  std::vector<std::uint64_t> ridx(ridx_bytes.size() / sizeof(std::uint64_t));
  if (!ridx.empty()) std::memcpy(ridx.data(), ridx_bytes.data(), ridx_bytes.size());
  const std::byte* in = rbuf.data();
  for (std::uint64_t w : ridx) {
    if (w >= world.size()) throw Error("replica share: world index out of range");
    unpack_at(world, std::size_t(w), in);
    in += world.packed_size(world.type()[std::size_t(w)]);
  }
}

void Replica::pull(const ParticleStore& world, std::span<const std::size_t> which, ParticleStore& local) const {
  std::vector<std::byte> rec;
  for (std::size_t i : which) {
    const std::size_t w = world_index(i);
    rec.resize(world.packed_size(world.type()[w]));
    world.pack(w, rec.data());
    unpack_at(local, i, rec.data());
  }
}

}  // namespace mpsph::domain
