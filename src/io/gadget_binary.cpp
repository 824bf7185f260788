// GADGET-2 binary snapshot format 1: Fortran-style records (a 4-byte length
// before and after each block): HEADER (256 bytes), POS, VEL, ID, MASS (only
// types whose MassTable entry is 0), U (gas). Multi-file ICs are not read here.

#include <bit>
#include <cstring>
#include <fstream>

#include "mpsph/core/error.hpp"
#include "mpsph/io/snapshot.hpp"

namespace mpsph::io {

namespace {

// bswap is C++23; GCC 12 lacks it.
constexpr std::uint32_t bswap(std::uint32_t v) { return __builtin_bswap32(v); }
constexpr std::uint64_t bswap(std::uint64_t v) { return __builtin_bswap64(v); }

// Byte offset of flag_entropy_instead_u in the 256-byte header (after
// npart, massarr, time, redshift, flag_sfr, flag_feedback, npartTotal,
// flag_cooling, num_files, BoxSize, Omega0, OmegaLambda, HubbleParam,
// flag_stellarage, flag_metals, npartTotalHighWord).
constexpr std::size_t kFlagEntropyOffset = 192;

struct Reader {
  std::ifstream in;
  std::string name;
  bool swap = false;
  std::uint64_t file_size = 0;

  std::uint64_t remaining() {
    const auto pos = in.tellg();
    return pos < 0 ? 0 : file_size - std::min<std::uint64_t>(file_size, std::uint64_t(pos));
  }
  std::uint32_t u32(const char* what) {
    std::uint32_t v;
    if (!in.read(reinterpret_cast<char*>(&v), 4)) throw Error(name + ": file ends inside the " + std::string(what) + " block");
    return swap ? bswap(v) : v;
  }
  // The next record's length marker, without consuming it.
  std::uint32_t peek_marker(const char* what) {
    const auto pos = in.tellg();
    const std::uint32_t n = u32(what);
    in.seekg(pos);
    return n;
  }
  // Returns the payload of the next record and checks its trailing marker.
  // The leading marker is checked against what is left of the file before
  // anything is allocated (a marker of 0xFFFFFFF0 is a corrupt file, not a
  // 4 GB block).
  std::vector<char> record(const char* what) {
    const std::uint32_t n = u32(what);
    if (std::uint64_t(n) + 4 > remaining())
      throw Error(name + ": " + what + " block: record marker says " + std::to_string(n) + " bytes but only " +
                  std::to_string(remaining()) + " remain in the file (truncated or corrupt)");
    std::vector<char> buf(n);
    if (!in.read(buf.data(), n)) throw Error(name + ": file ends inside the " + std::string(what) + " block");
    if (u32(what) != n) throw Error(name + ": " + what + " block: record markers disagree (corrupt file?)");
    return buf;
  }
  template <class T>
  T get(const std::vector<char>& b, std::size_t off) const {
    T v;
    std::memcpy(&v, b.data() + off, sizeof(T));
    if (swap) {
      if constexpr (sizeof(T) == 4) {
        auto x = bswap(std::bit_cast<std::uint32_t>(v));
        v = std::bit_cast<T>(x);
      } else if constexpr (sizeof(T) == 8) {
        auto x = bswap(std::bit_cast<std::uint64_t>(v));
        v = std::bit_cast<T>(x);
      }
    }
    return v;
  }
  double real(const std::vector<char>& b, std::size_t k, std::size_t width) const {
    return width == 8 ? get<double>(b, 8 * k) : double(get<float>(b, 4 * k));
  }
};

}  // namespace

SnapshotInfo read_gadget_binary(const std::filesystem::path& path, ParticleStore& store) {
  Reader r;
  r.name = path.string();
  r.in.open(path, std::ios::binary);
  if (!r.in) throw Error(r.name + ": cannot open");
  std::uint32_t first;
  if (!r.in.read(reinterpret_cast<char*>(&first), 4)) throw Error(r.name + ": empty file");
  if (first == 256) r.swap = false;
  else if (bswap(first) == 256) r.swap = true;
  else throw Error(r.name + ": neither HDF5 nor GADGET binary format 1 (first record is not a 256-byte header)");
  r.file_size = std::filesystem::file_size(path);
  r.in.seekg(0);
  const auto hdr = r.record("HEADER");
  std::array<std::size_t, kNumTypes> n{};
  std::array<double, kNumTypes> mt{};
  std::size_t ntot = 0;
  for (int t = 0; t < kNumTypes; ++t) {
    const std::int32_t v = r.get<std::int32_t>(hdr, 4 * t);
    if (v < 0) throw Error(r.name + ": HEADER: negative particle count for type " + std::to_string(t));
    n[t] = std::size_t(v);
    ntot += n[t];
    mt[t] = r.get<double>(hdr, 24 + 8 * t);
  }
  if (r.get<std::int32_t>(hdr, 24 + 48 + 16 + 8 + 24 + 4) > 1)
    throw Error(r.name + ": multi-file GADGET binary ICs are not supported; join them or convert to HDF5");
  if (n[5] > 0) throw Error(r.name + ": particle type 5 (black holes) is not supported by mpsph");
  if (const std::int32_t f = r.get<std::int32_t>(hdr, kFlagEntropyOffset); f != 0)
    throw Error(r.name + ": HEADER: flag_entropy_instead_u = " + std::to_string(f) +
                ": the U block would hold entropies, which mpsph cannot start from; write u and set the flag to 0");
  if (ntot == 0) throw Error(r.name + ": HEADER: the particle counts are all 0 (no particles to read)");
  // The counts against the file before anything is allocated: the POS
  // block must hold 3 floats or doubles per particle, and be in the file.
  if (const std::uint64_t pos_bytes = r.peek_marker("POS"); pos_bytes != ntot * 12 && pos_bytes != ntot * 24)
    throw Error(r.name + ": HEADER counts " + std::to_string(ntot) + " particles but the POS block has " +
                std::to_string(pos_bytes) + " bytes, not " + std::to_string(ntot * 12) + " (float) or " +
                std::to_string(ntot * 24) + " (double)");
  if (ntot * 12 * 2 > r.remaining())
    throw Error(r.name + ": HEADER counts " + std::to_string(ntot) + " particles, more than the " +
                std::to_string(r.remaining()) + " bytes after the header can hold (truncated or corrupt)");
  SnapshotInfo info;
  info.time = r.get<double>(hdr, 72);
  info.box_size = r.get<double>(hdr, 24 + 48 + 16 + 8 + 24 + 8);

  reserve_particles(store, n, r.name);
  auto read_vec = [&](const char* what, std::vector<Vec3>& out) {
    const auto b = r.record(what);
    if (b.size() != ntot * 12 && b.size() != ntot * 24)
      throw Error(r.name + ": " + what + " block has " + std::to_string(b.size()) + " bytes, expected " +
                  std::to_string(ntot * 12) + " (float) or " + std::to_string(ntot * 24) + " (double)");
    const std::size_t w = b.size() / (ntot * 3);
    for (std::size_t i = 0; i < ntot; ++i)
      for (int k = 0; k < 3; ++k) out[i][k] = r.real(b, 3 * i + k, w);
  };
  read_vec("POS", store.pos());
  read_vec("VEL", store.vel());
  {
    const auto b = r.record("ID");
    if (b.size() != ntot * 4 && b.size() != ntot * 8)
      throw Error(r.name + ": ID block has " + std::to_string(b.size()) + " bytes for " + std::to_string(ntot) + " particles");
    for (std::size_t i = 0; i < ntot; ++i)
      store.id()[i] = b.size() == ntot * 8 ? r.get<std::uint64_t>(b, 8 * i) : r.get<std::uint32_t>(b, 4 * i);
  }
  std::size_t nvar = 0;
  for (int t = 0; t < kNumTypes; ++t)
    if (mt[t] == 0) nvar += n[t];
  std::size_t width = 4;
  if (nvar > 0) {
    const auto b = r.record("MASS");
    if (b.size() != nvar * 4 && b.size() != nvar * 8)
      throw Error(r.name + ": MASS block has " + std::to_string(b.size()) + " bytes for " + std::to_string(nvar) +
                  " particles with individual masses");
    width = b.size() / nvar;
    std::size_t k = 0, i = 0;
    for (int t = 0; t < kNumTypes; ++t)
      for (std::size_t j = 0; j < n[t]; ++j, ++i) store.mass()[i] = mt[t] == 0 ? r.real(b, k++, width) : mt[t];
  } else {
    std::size_t i = 0;
    for (int t = 0; t < kNumTypes; ++t)
      for (std::size_t j = 0; j < n[t]; ++j) store.mass()[i++] = mt[t];
  }
  if (n[0] > 0) {
    auto& u = store.add<double>("InternalEnergy", Family::Gas);
    const auto b = r.record("U");
    if (b.size() != n[0] * 4 && b.size() != n[0] * 8)
      throw Error(r.name + ": U block has " + std::to_string(b.size()) + " bytes for " + std::to_string(n[0]) + " gas particles");
    const std::size_t w = b.size() / n[0];
    for (std::size_t i = 0; i < n[0]; ++i) u[i] = r.real(b, i, w);
  }
  validate_particles(store, r.name);
  return info;
}

}  // namespace mpsph::io
