#include "mpsph/core/particles.hpp"

#include "mpsph/core/archive.hpp"

#include <algorithm>
#include <numeric>

namespace mpsph {

ParticleStore::ParticleStore() {
  pos_ = &add<Vec3>("Coordinates", Family::All);
  vel_ = &add<Vec3>("Velocities", Family::All);
  mass_ = &add<double>("Masses", Family::All);
  id_ = &add<std::uint64_t>("ParticleIDs", Family::All);
  type_ = &add<std::uint8_t>("ParticleType", Family::All);
}

ColumnBase* ParticleStore::find(std::string_view name) const {
  for (const auto& c : columns_)
    if (c->name() == name) return c.get();
  return nullptr;
}

std::vector<const ColumnBase*> ParticleStore::columns() const {
  std::vector<const ColumnBase*> out;
  for (const auto& c : columns_) out.push_back(c.get());
  return out;
}

void ParticleStore::reset(const std::array<std::size_t, kNumTypes>& counts) {
  if (counts[5] != 0) throw Error("particle type 5 (black holes) is not supported");
  count_ = counts;
  std::size_t n = 0;
  for (auto c : counts) n += c;
  for (auto& c : columns_) {
    const std::size_t len = c->family() == Family::All ? n : c->family() == Family::Gas ? counts[0] : counts[4];
    c->resize(0);
    c->resize(len);
  }
  std::size_t k = 0;
  for (int t = 0; t < kNumTypes; ++t)
    for (std::size_t i = 0; i < counts[t]; ++i) (*type_)[k++] = static_cast<std::uint8_t>(t);
}

void ParticleStore::apply(std::span<const std::size_t> order,
                          const std::array<std::size_t, kNumTypes>& counts) {
  // Family orders derived from the global one: gas stays in front, stars at
  // the back, so a family index is a global index minus the family's start.
  const std::size_t old_star_begin = star_begin();
  std::size_t n_new = 0;
  for (auto c : counts) n_new += c;
  const std::size_t new_star_begin = n_new - counts[4];
  std::vector<std::size_t> gas_order(order.begin(), order.begin() + counts[0]);
  std::vector<std::size_t> star_order;
  star_order.reserve(counts[4]);
  for (std::size_t k = new_star_begin; k < n_new; ++k) star_order.push_back(order[k] - old_star_begin);
  for (auto& c : columns_) {
    if (c->family() == Family::All) c->gather(order);
    else if (c->family() == Family::Gas) c->gather(gas_order);
    else c->gather(star_order);
  }
  count_ = counts;
}

void ParticleStore::permute(std::span<const std::size_t> order) {
  if (order.size() != size()) throw Error("ParticleStore::permute: order has the wrong length");
  const auto& t = *type_;
  std::vector<char> used(size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (order[k] >= size() || t[order[k]] != t[k])
      throw Error("ParticleStore::permute: order does not keep particle types in place");
    if (used[order[k]]++) throw Error("ParticleStore::permute: order is not a permutation");
  }
  apply(order, count_);
}

std::size_t ParticleStore::append_stars(std::span<const std::size_t> parent) {
  // Build the new global order: everything as it is, then the parents again
  // (their All-family fields become the stars' fields). Star-family fields
  // of the new entries are then zeroed.
  const std::size_t n = size();
  std::vector<std::size_t> order(n + parent.size());
  std::iota(order.begin(), order.begin() + n, std::size_t{0});
  const std::size_t old_nstar = n_star();
  for (std::size_t k = 0; k < parent.size(); ++k) {
    if (parent[k] >= n_gas()) throw Error("append_stars: parent is not a gas particle");
    order[n + k] = parent[k];
  }
  for (auto& c : columns_) {
    if (c->family() == Family::All) c->gather(order);
    else if (c->family() == Family::Star) {
      c->resize(old_nstar + parent.size());  // new entries value-initialised
    }
  }
  for (std::size_t k = 0; k < parent.size(); ++k) (*type_)[n + k] = 4;
  count_[4] += parent.size();
  return n;
}

void ParticleStore::remove(std::span<const std::size_t> which) {
  std::vector<char> gone(size(), 0);
  for (auto i : which) {
    if (i >= size()) throw Error("ParticleStore::remove: index out of range");
    gone[i] = 1;
  }
  std::vector<std::size_t> order;
  order.reserve(size());
  auto counts = count_;
  for (std::size_t i = 0; i < size(); ++i) {
    if (gone[i]) --counts[(*type_)[i]];
    else order.push_back(i);
  }
  apply(order, counts);
}

std::size_t ParticleStore::packed_size(int t) const {
  std::size_t b = 0;
  for (const auto& c : columns_) {
    if (c->family() == Family::All || (c->family() == Family::Gas && t == 0) ||
        (c->family() == Family::Star && t == 4))
      b += c->bytes_per_entry();
  }
  return b;
}

void ParticleStore::pack(std::size_t i, std::byte* out) const {
  const int t = (*type_)[i];
  for (const auto& c : columns_) {
    if (c->family() == Family::All) c->pack(i, out);
    else if (c->family() == Family::Gas && t == 0) c->pack(i, out);
    else if (c->family() == Family::Star && t == 4) c->pack(i - star_begin(), out);
    else continue;
    out += c->bytes_per_entry();
  }
}

void ParticleStore::append_packed(std::span<const int> types, const std::byte* in) {
  // Make room: new counts, then an order that places each old particle at
  // its type's block and leaves the new slots at the end of each block.
  auto counts = count_;
  for (int t : types) {
    if (t < 0 || t > 4) throw Error("append_packed: unsupported particle type");
    ++counts[t];
  }
  std::array<std::size_t, kNumTypes> begin_new{}, begin_old{};
  for (int t = 1; t < kNumTypes; ++t) {
    begin_new[t] = begin_new[t - 1] + counts[t - 1];
    begin_old[t] = begin_old[t - 1] + count_[t - 1];
  }
  const std::size_t n_new = begin_new[kNumTypes - 1] + counts[kNumTypes - 1];
  // Resize by hand: gather cannot create entries.
  std::vector<std::size_t> order(n_new, 0);
  std::vector<std::size_t> slot_of_record(types.size());
  std::array<std::size_t, kNumTypes> fill{};
  for (int t = 0; t < kNumTypes; ++t) {
    for (std::size_t i = 0; i < count_[t]; ++i) order[begin_new[t] + i] = begin_old[t] + i;
    fill[t] = begin_new[t] + count_[t];
  }
  for (std::size_t k = 0; k < types.size(); ++k) slot_of_record[k] = fill[types[k]]++;
  // Existing entries are re-gathered; new slots point at entry 0 (a dummy
  // entry is made for empty columns) and are overwritten below.
  const std::size_t star_begin_new = n_new - counts[4];
  std::vector<std::size_t> gas_order(counts[0], 0), star_order(counts[4], 0);
  for (std::size_t i = 0; i < count_[0]; ++i) gas_order[i] = i;
  for (std::size_t i = 0; i < count_[4]; ++i) star_order[i] = i;
  for (auto& c : columns_) {
    const auto& o = c->family() == Family::All ? order : c->family() == Family::Gas ? gas_order : star_order;
    if (c->size() == 0 && !o.empty()) c->resize(1);
    c->gather(o);
  }
  count_ = counts;
  for (std::size_t k = 0; k < types.size(); ++k) {
    const std::size_t i = slot_of_record[k];
    const int t = types[k];
    for (auto& c : columns_) {
      if (c->family() == Family::All) c->unpack(i, in);
      else if (c->family() == Family::Gas && t == 0) c->unpack(i, in);
      else if (c->family() == Family::Star && t == 4) c->unpack(i - star_begin_new, in);
      else continue;
      in += c->bytes_per_entry();
    }
  }
}

std::size_t ParticleStore::bytes_allocated() const {
  std::size_t b = 0;
  for (const auto& c : columns_) b += c->size() * c->bytes_per_entry();
  return b;
}

namespace {
std::string column_descriptor(const ColumnBase& c) {
  const char* fam = c.family() == Family::All ? "all" : c.family() == Family::Gas ? "gas" : "star";
  return c.name() + " " + fam + " " + std::to_string(c.bytes_per_entry()) + "\n";
}
}  // namespace

void ParticleStore::save(ArchiveWriter& a, const std::string& prefix) const {
  a.put(prefix + "counts", count_);
  std::string columns;
  for (const auto& c : columns_) columns += column_descriptor(*c);
  a.put_string(prefix + "columns", columns);
  for (const auto& c : columns_) {
    const auto b = c->raw();
    a.put_bytes(prefix + "col/" + c->name(), b.data(), b.size());
  }
}

void ParticleStore::load(const ArchiveReader& a, const std::string& prefix) {
  std::string mine;
  for (const auto& c : columns_) mine += column_descriptor(*c);
  const std::string theirs = a.get_string(prefix + "columns");
  if (mine != theirs)
    throw a.error("the checkpoint's particle fields differ from this run's (were modules switched on or off?):\n"
                  "  checkpoint: " + theirs + "  this run:   " + mine);
  reset(a.get<std::array<std::size_t, kNumTypes>>(prefix + "counts"));
  for (const auto& c : columns_) {
    const auto from = a.bytes(prefix + "col/" + c->name());
    const auto to = c->raw();
    if (from.size() != to.size())
      throw a.error("field " + c->name() + ": " + std::to_string(from.size()) + " bytes, expected " +
                    std::to_string(to.size()));
    std::copy(from.begin(), from.end(), to.begin());
  }
}

}  // namespace mpsph
