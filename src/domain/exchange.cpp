#include "mpsph/domain/exchange.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "mpsph/core/error.hpp"
#include "mpsph/domain/collectives.hpp"

namespace mpsph::domain {

namespace {

template <class T>
bool add_if(ParticleStore& s, const ColumnBase& c) {
  if (c.type() != typeid(T)) return false;
  s.add<T>(c.name(), c.family());
  return true;
}

// Records and types of the listed particles, back to back.
void pack_list(const ParticleStore& s, std::span<const std::size_t> which, std::vector<std::byte>& bytes,
               std::vector<std::uint8_t>& types) {
  std::size_t total = 0;
  for (std::size_t i : which) total += s.packed_size(s.type()[i]);
  bytes.resize(total);
  types.resize(which.size());
  std::byte* out = bytes.data();
  for (std::size_t k = 0; k < which.size(); ++k) {
    const std::size_t i = which[k];
    types[k] = s.type()[i];
    s.pack(i, out);
    out += s.packed_size(types[k]);
  }
}

std::vector<int> type_list(const std::vector<std::byte>& bytes) {
  std::vector<int> t(bytes.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = int(std::to_integer<std::uint8_t>(bytes[k]));
  return t;
}

}  // namespace

ParticleStore empty_like(const ParticleStore& like) {
  ParticleStore s;
  for (const ColumnBase* c : like.columns()) {
    if (s.has(c->name())) continue;  // core fields exist in every store
    const bool ok = add_if<double>(s, *c) || add_if<float>(s, *c) || add_if<Vec3>(s, *c) ||
                    add_if<std::uint8_t>(s, *c) || add_if<std::int32_t>(s, *c) || add_if<std::uint32_t>(s, *c) ||
                    add_if<std::int64_t>(s, *c) || add_if<std::uint64_t>(s, *c);
    if (!ok)
      throw Error("particle field '" + c->name() + "' has an element type the domain exchange does not know; add it to "
                  "empty_like in src/domain/exchange.cpp");
  }
  return s;
}

void unpack_at(ParticleStore& store, std::size_t i, const std::byte* in) {
  const int t = store.type()[i];
  const std::size_t star = store.star_begin();
  // The store is ours to modify; columns() only hands out const views.
  // (ParticleStore::unpack(i, bytes) in core would make this cast unnecessary.)
  for (const ColumnBase* cc : store.columns()) {
    auto* c = const_cast<ColumnBase*>(cc);
    if (c->family() == Family::All) c->unpack(i, in);
    else if (c->family() == Family::Gas && t == 0) c->unpack(i, in);
    else if (c->family() == Family::Star && t == 4) c->unpack(i - star, in);
    else continue;
    in += c->bytes_per_entry();
  }
}

ExchangeStats exchange_particles(ParticleStore& store, std::span<const int> dest, const Comm& comm) {
  const int P = comm.size(), me = comm.rank();
  const std::size_t nP = std::size_t(P);
  if (dest.size() != store.size()) throw Error("particle exchange: destination list does not match the store");
  ExchangeStats st;
  if (P == 1) return st;
  std::vector<std::vector<std::size_t>> leaving(nP);
  for (std::size_t i = 0; i < dest.size(); ++i) {
    if (dest[i] < 0 || dest[i] >= P) throw Error("particle exchange: invalid destination rank " + std::to_string(dest[i]));
    if (dest[i] != me) leaving[std::size_t(dest[i])].push_back(i);
  }
  std::vector<std::size_t> order;
  std::vector<std::uint64_t> n_send(nP, 0), b_send(nP, 0);
  for (int r = 0; r < P; ++r) {
    n_send[std::size_t(r)] = leaving[std::size_t(r)].size();
    for (std::size_t i : leaving[std::size_t(r)]) b_send[std::size_t(r)] += store.packed_size(store.type()[i]);
    order.insert(order.end(), leaving[std::size_t(r)].begin(), leaving[std::size_t(r)].end());
  }
  std::vector<std::byte> sbuf;
  std::vector<std::uint8_t> stypes;
  pack_list(store, order, sbuf, stypes);
  const auto rtypes = exchange_bytes(std::as_bytes(std::span(stypes)), n_send, comm);
  const auto rbuf = exchange_bytes(sbuf, b_send, comm);

  std::sort(order.begin(), order.end());
  if (!order.empty()) store.remove(order);  // (remove re-gathers every column)
  const std::vector<int> types = type_list(rtypes);
  if (!types.empty()) store.append_packed(types, rbuf.data());
  st.sent = order.size();
  st.received = types.size();
  return st;
}

void collect_particles(const ParticleStore& local, ParticleStore& out, const Comm& comm, bool all_ranks) {
  std::vector<std::size_t> all(local.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<std::byte> sbuf;
  std::vector<std::uint8_t> stypes;
  pack_list(local, all, sbuf, stypes);
  const auto rtypes = gather_bytes(std::as_bytes(std::span(stypes)), comm, all_ranks);
  const auto rbuf = gather_bytes(sbuf, comm, all_ranks);
  out = empty_like(local);
  const std::vector<int> types = type_list(rtypes);
  if (!types.empty()) out.append_packed(types, rbuf.data());
}

}  // namespace mpsph::domain
