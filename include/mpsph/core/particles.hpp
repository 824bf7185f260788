#pragma once
// The particle store: structure-of-arrays, one column per field.
//
// Particles are kept in type order: gas (type 0) first, then collisionless
// types 1-3, then stars (type 4) last. Columns belong to a family:
//   All  - one entry per particle (positions, velocities, masses, ...)
//   Gas  - one entry per gas particle, index i in [0, n_gas())
//   Star - one entry per star, index i - star_begin()
// so a gas-only field costs nothing for dark matter, and a field exists only
// when the module that owns it adds it. Every operation that moves particles
// (sorting, exchange between ranks, spawning, removal) goes through the column
// list, so a field added by any module moves with its particle automatically.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "mpsph/core/error.hpp"

namespace mpsph {

using Vec3 = std::array<double, 3>;

enum class Family { All, Gas, Star };

inline constexpr int kNumTypes = 6;  // GADGET particle types 0..5 (5 reserved)

class ColumnBase {
 public:
  ColumnBase(std::string name, Family family) : name_(std::move(name)), family_(family) {}
  virtual ~ColumnBase() = default;
  const std::string& name() const { return name_; }
  Family family() const { return family_; }
  virtual const std::type_info& type() const = 0;
  virtual std::size_t size() const = 0;
  virtual std::size_t bytes_per_entry() const = 0;
  virtual void resize(std::size_t n) = 0;
  // new[k] = old[order[k]]; order.size() becomes the new length.
  virtual void gather(std::span<const std::size_t> order) = 0;
  virtual void pack(std::size_t i, std::byte* out) const = 0;
  virtual void unpack(std::size_t i, const std::byte* in) = 0;
  // The column's entries as bytes (checkpoints).
  virtual std::span<const std::byte> raw() const = 0;
  virtual std::span<std::byte> raw() = 0;

 private:
  std::string name_;
  Family family_;
};

template <class T>
class Column final : public ColumnBase {
 public:
  using ColumnBase::ColumnBase;
  std::vector<T> data;
  const std::type_info& type() const override { return typeid(T); }
  std::size_t size() const override { return data.size(); }
  std::size_t bytes_per_entry() const override { return sizeof(T); }
  void resize(std::size_t n) override { data.resize(n); }
  void gather(std::span<const std::size_t> order) override {
    std::vector<T> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = data[order[k]];
    data.swap(out);
  }
  void pack(std::size_t i, std::byte* out) const override {
    const auto* src = reinterpret_cast<const std::byte*>(&data[i]);
    std::copy(src, src + sizeof(T), out);
  }
  void unpack(std::size_t i, const std::byte* in) override {
    std::copy(in, in + sizeof(T), reinterpret_cast<std::byte*>(&data[i]));
  }
  std::span<const std::byte> raw() const override { return std::as_bytes(std::span(data)); }
  std::span<std::byte> raw() override { return std::as_writable_bytes(std::span(data)); }
};

class ArchiveWriter;
class ArchiveReader;

class ParticleStore {
 public:
  ParticleStore();
  ParticleStore(const ParticleStore&) = delete;
  ParticleStore& operator=(const ParticleStore&) = delete;
  ParticleStore(ParticleStore&&) = default;
  ParticleStore& operator=(ParticleStore&&) = default;

  // Core fields, present in every scene (columns never move in memory, so
  // these pointers stay valid when the store is moved).
  std::vector<Vec3>& pos() { return *pos_; }
  std::vector<Vec3>& vel() { return *vel_; }
  std::vector<double>& mass() { return *mass_; }
  std::vector<std::uint64_t>& id() { return *id_; }
  std::vector<std::uint8_t>& type() { return *type_; }
  const std::vector<Vec3>& pos() const { return *pos_; }
  const std::vector<Vec3>& vel() const { return *vel_; }
  const std::vector<double>& mass() const { return *mass_; }
  const std::vector<std::uint64_t>& id() const { return *id_; }
  const std::vector<std::uint8_t>& type() const { return *type_; }

  std::size_t size() const { return pos_ ? pos_->size() : 0; }
  std::size_t n_gas() const { return count_[0]; }
  std::size_t n_star() const { return count_[4]; }
  std::size_t star_begin() const { return size() - n_star(); }
  std::size_t count(int t) const { return count_[t]; }
  const std::array<std::size_t, kNumTypes>& counts() const { return count_; }

  // Adds a field; throws if the name exists with another type or family.
  template <class T>
  std::vector<T>& add(const std::string& name, Family family);
  template <class T>
  std::vector<T>& get(std::string_view name);
  template <class T>
  const std::vector<T>& get(std::string_view name) const;
  bool has(std::string_view name) const { return find(name) != nullptr; }
  std::vector<const ColumnBase*> columns() const;

  // Replaces the content with `counts[t]` particles of each type, columns
  // resized and zero-initialised (core fields too). Types must be 0..4.
  void reset(const std::array<std::size_t, kNumTypes>& counts);

  // Reorders particles so that new slot k holds old particle order[k]. The
  // order must keep type order (gas first, stars last); checked.
  void permute(std::span<const std::size_t> order);

  // Appends one star per entry of `parent` (a gas index), copying the
  // All-family fields of the parent; star-family fields are zeroed. Returns
  // the index of the first new star.
  std::size_t append_stars(std::span<const std::size_t> parent);

  // Removes the listed particles (any type), keeping type order.
  void remove(std::span<const std::size_t> which);

  // Bytes needed to pack one particle of type t (for exchange between ranks),
  // and packing/unpacking of all its fields.
  std::size_t packed_size(int t) const;
  void pack(std::size_t i, std::byte* out) const;
  // Appends particles of the given types unpacked from `in` (types[k] is the
  // type of the k-th record), keeping type order.
  void append_packed(std::span<const int> types, const std::byte* in);

  std::size_t bytes_allocated() const;

  // Every column, bit for bit, under `prefix` (checkpoints). load() needs
  // the same set of columns (name, family, entry size) as the archive holds
  // and throws mpsph::Error naming the first difference.
  void save(ArchiveWriter& a, const std::string& prefix) const;
  void load(const ArchiveReader& a, const std::string& prefix);

 private:
  ColumnBase* find(std::string_view name) const;
  // Applies a global order (old index per new slot, new counts) to all columns.
  void apply(std::span<const std::size_t> order, const std::array<std::size_t, kNumTypes>& counts);

  std::vector<std::unique_ptr<ColumnBase>> columns_;
  std::array<std::size_t, kNumTypes> count_{};
  std::vector<Vec3>* pos_ = nullptr;
  std::vector<Vec3>* vel_;
  std::vector<double>* mass_;
  std::vector<std::uint64_t>* id_;
  std::vector<std::uint8_t>* type_;
};

template <class T>
std::vector<T>& ParticleStore::add(const std::string& name, Family family) {
  if (ColumnBase* c = find(name)) {
    if (c->type() != typeid(T) || c->family() != family)
      throw Error("particle field '" + name + "' added twice with different type or family");
    return static_cast<Column<T>*>(c)->data;
  }
  auto col = std::make_unique<Column<T>>(name, family);
  const std::size_t n = family == Family::All ? size() : family == Family::Gas ? n_gas() : n_star();
  col->data.resize(n);
  auto& ref = col->data;
  columns_.push_back(std::move(col));
  return ref;
}

template <class T>
std::vector<T>& ParticleStore::get(std::string_view name) {
  ColumnBase* c = find(name);
  if (!c) throw Error("particle field '" + std::string(name) + "' does not exist in this scene");
  if (c->type() != typeid(T)) throw Error("particle field '" + std::string(name) + "' has another type");
  return static_cast<Column<T>*>(c)->data;
}

template <class T>
const std::vector<T>& ParticleStore::get(std::string_view name) const {
  return const_cast<ParticleStore*>(this)->get<T>(name);
}

}  // namespace mpsph
