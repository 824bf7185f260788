// GADGET-2 binary format 1 ICs: both byte orders, dispatch by signature, and
// clear errors for truncated or inconsistent files.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "io_test_util.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/io/snapshot.hpp"

namespace {

namespace fs = std::filesystem;

// Builds a format-1 file byte by byte; `swap` writes big-endian on this machine.
class BinaryWriter {
 public:
  explicit BinaryWriter(bool swap) : swap_(swap) {}
  template <class T>
  void put(std::vector<char>& b, T v) const {
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (swap_) std::reverse(raw, raw + sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
  }
  void record(const std::vector<char>& payload) {
    put(out_, std::uint32_t(payload.size()));
    out_.insert(out_.end(), payload.begin(), payload.end());
    put(out_, std::uint32_t(payload.size()));
  }
  const std::vector<char>& bytes() const { return out_; }

 private:
  bool swap_;
  std::vector<char> out_;
};

// 3 gas with individual masses (MassTable[0] = 0) and 2 dark-matter
// particles with MassTable[1] = 0.5.
struct TinyIc {
  std::vector<std::array<float, 3>> pos, vel;
  std::vector<std::uint32_t> id;
  std::vector<float> gas_mass, u;
  double time = 0.25, box = 10.0, hubble = 0.7, dm_mass = 0.5;
  TinyIc() {
    for (int i = 0; i < 5; ++i) {
      pos.push_back({0.1f * i + 1.0f / 3.0f, -0.2f * i, 1.5f + i});
      vel.push_back({10.0f / 3.0f * i, 1.0f, -2.5f * i});
      id.push_back(std::uint32_t(1000 + 7 * i));
    }
    gas_mass = {0.01f, 0.02f, 1.0f / 30.0f};
    u = {100.0f / 3.0f, 50.0f, 75.5f};
  }
};

std::vector<char> encode(const TinyIc& ic, bool swap) {
  BinaryWriter w(swap);
  std::vector<char> h;
  const std::int32_t npart[6] = {3, 2, 0, 0, 0, 0};
  for (auto n : npart) w.put(h, n);
  const double mass[6] = {0.0, ic.dm_mass, 0, 0, 0, 0};
  for (auto m : mass) w.put(h, m);
  w.put(h, ic.time);
  w.put(h, 0.0);            // redshift
  w.put(h, std::int32_t(0));  // flag_sfr
  w.put(h, std::int32_t(0));  // flag_feedback
  for (auto n : npart) w.put(h, n);  // npartTotal
  w.put(h, std::int32_t(0));  // flag_cooling
  w.put(h, std::int32_t(1));  // num_files
  w.put(h, ic.box);
  w.put(h, 0.3);  // Omega0
  w.put(h, 0.7);  // OmegaLambda
  w.put(h, ic.hubble);
  EXPECT_EQ(h.size(), 160u);
  h.resize(256, 0);
  w.record(h);
  std::vector<char> b;
  for (const auto& p : ic.pos)
    for (float x : p) w.put(b, x);
  w.record(b);
  b.clear();
  for (const auto& v : ic.vel)
    for (float x : v) w.put(b, x);
  w.record(b);
  b.clear();
  for (auto i : ic.id) w.put(b, i);
  w.record(b);
  b.clear();
  for (float m : ic.gas_mass) w.put(b, m);
  w.record(b);
  b.clear();
  for (float x : ic.u) w.put(b, x);
  w.record(b);
  return w.bytes();
}

void write_bytes(const fs::path& f, const std::vector<char>& b) {
  std::ofstream o(f, std::ios::binary);
  o.write(b.data(), std::streamsize(b.size()));
}

void expect_matches(const TinyIc& ic, const mpsph::ParticleStore& s, const mpsph::io::SnapshotInfo& info) {
  EXPECT_EQ(info.time, ic.time);
  EXPECT_EQ(info.box_size, ic.box);
  ASSERT_EQ(s.counts(), (std::array<std::size_t, 6>{3, 2, 0, 0, 0, 0}));
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(s.id()[i], ic.id[i]);
    EXPECT_EQ(s.type()[i], i < 3 ? 0 : 1);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(s.pos()[i][k], double(ic.pos[i][k])) << i;
      EXPECT_EQ(s.vel()[i][k], double(ic.vel[i][k])) << i;
    }
    EXPECT_EQ(s.mass()[i], i < 3 ? double(ic.gas_mass[i]) : ic.dm_mass) << i;
  }
  ASSERT_TRUE(s.has("InternalEnergy"));
  const auto& u = s.get<double>("InternalEnergy");
  ASSERT_EQ(u.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(u[i], double(ic.u[i]));
}

TEST(GadgetBinary, NativeByteOrderFileIsReadExactly) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  const auto f = dir / "ic.gadget";
  write_bytes(f, encode(ic, false));
  mpsph::ParticleStore s;
  const auto info = mpsph::io::read_gadget_binary(f, s);
  expect_matches(ic, s, info);
}

TEST(GadgetBinary, ReadInitialConditionsDispatchesOnTheSignature) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  const auto f = dir / "ic.hdf5";  // the name must not matter, only the content
  write_bytes(f, encode(ic, false));
  mpsph::ParticleStore s;
  const auto info = mpsph::io::read_initial_conditions(f, s);
  expect_matches(ic, s, info);
}

TEST(GadgetBinary, ByteSwappedFileIsReadExactly) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  const auto f = dir / "ic_swapped.gadget";
  const auto bytes = encode(ic, true);
  ASSERT_NE(bytes, encode(ic, false));
  write_bytes(f, bytes);
  mpsph::ParticleStore s;
  expect_matches(ic, s, mpsph::io::read_gadget_binary(f, s));
  mpsph::ParticleStore s2;
  expect_matches(ic, s2, mpsph::io::read_initial_conditions(f, s2));
}

TEST(GadgetBinary, TruncatedFileGivesAClearError) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  const auto full = encode(ic, false);
  // Inside the header, inside POS, inside a trailing marker, before U.
  for (std::size_t len : {std::size_t(2), std::size_t(100), std::size_t(264 + 30), full.size() - 2,
                          full.size() - (8 + 12)}) {
    const auto f = dir / ("cut_" + std::to_string(len) + ".gadget");
    write_bytes(f, std::vector<char>(full.begin(), full.begin() + std::ptrdiff_t(len)));
    mpsph::ParticleStore s;
    std::string e;
    try {
      mpsph::io::read_initial_conditions(f, s);
    } catch (const mpsph::Error& err) {
      e = err.what();
    }
    EXPECT_NE(e, "") << "length " << len;
    EXPECT_NE(e.find(f.string()), std::string::npos) << e;
  }
}

TEST(GadgetBinary, DisagreeingRecordMarkersAreReported) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  auto bytes = encode(ic, false);
  // Trailing marker of the POS block (header record is 4 + 256 + 4 bytes).
  const std::size_t pos_trailer = 264 + 4 + 5 * 12;
  const std::uint32_t wrong = 61;
  std::memcpy(bytes.data() + pos_trailer, &wrong, 4);
  const auto f = dir / "ic.gadget";
  write_bytes(f, bytes);
  mpsph::ParticleStore s;
  try {
    mpsph::io::read_gadget_binary(f, s);
    ADD_FAILURE() << "no error";
  } catch (const mpsph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("POS"), std::string::npos) << e.what();
  }
}

TEST(GadgetBinary, NeitherHdf5NorGadgetIsRejected) {
  mpsph_test::TempDir dir;
  const auto f = dir / "junk.dat";
  write_bytes(f, std::vector<char>(300, 'x'));
  mpsph::ParticleStore s;
  EXPECT_THROW(mpsph::io::read_initial_conditions(f, s), mpsph::Error);
}

TEST(GadgetBinary, InvalidParticleDataIsValidatedLikeHdf5) {
  mpsph_test::TempDir dir;
  TinyIc ic;
  ic.id[4] = ic.id[0];  // duplicate
  const auto f = dir / "dup.gadget";
  write_bytes(f, encode(ic, false));
  mpsph::ParticleStore s;
  try {
    mpsph::io::read_gadget_binary(f, s);
    ADD_FAILURE() << "no error";
  } catch (const mpsph::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ParticleIDs"), std::string::npos) << m;
    EXPECT_NE(m.find("particle ID 1000 "), std::string::npos) << m;
  }
}

}  // namespace

namespace {
std::string binary_error(const fs::path& f) {
  mpsph::ParticleStore s;
  try {
    mpsph::io::read_gadget_binary(f, s);
  } catch (const mpsph::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Issue 21: read_vec divided by ntot * 3 (SIGFPE) when every count was 0.
TEST(GadgetBinary, ZeroParticlesIsAnErrorNotADivisionByZero) {
  mpsph_test::TempDir dir;
  BinaryWriter w(false);
  std::vector<char> h(256, 0);
  const std::int32_t one = 1;
  std::memcpy(h.data() + 124, &one, 4);  // num_files
  w.record(h);
  const auto f = dir / "empty.gadget";
  write_bytes(f, w.bytes());
  const std::string e = binary_error(f);
  EXPECT_NE(e.find(f.string() + ": HEADER: the particle counts are all 0"), std::string::npos) << e;
}

// Counts and record markers are checked against the file before anything is
// allocated: a marker of 0xFFFFFFF0 or 2^31 particles in a small file gave
// std::bad_alloc.
TEST(GadgetBinary, CountsAndMarkersBeyondTheFileAreRejectedBeforeAllocation) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  auto bytes = encode(ic, false);
  const std::uint32_t huge = 0xFFFFFFF0u;
  const std::size_t vel_marker = 264 + 4 + 5 * 12 + 4;
  std::memcpy(bytes.data() + vel_marker, &huge, 4);
  const auto f = dir / "marker.gadget";
  write_bytes(f, bytes);
  std::string e = binary_error(f);
  EXPECT_NE(e.find("VEL block: record marker says 4294967280 bytes but only"), std::string::npos) << e;

  bytes = encode(ic, false);
  const std::int32_t many = 0x7FFFFFFF - 3;
  std::memcpy(bytes.data() + 4 + 4, &many, 4);  // npart[1]
  const auto g = dir / "counts.gadget";
  write_bytes(g, bytes);
  e = binary_error(g);
  EXPECT_NE(e.find("HEADER counts 2147483647 particles but the POS block has 60 bytes"), std::string::npos) << e;
}

TEST(GadgetBinary, EntropyInsteadOfUIsRejected) {
  mpsph_test::TempDir dir;
  const TinyIc ic;
  auto bytes = encode(ic, false);
  const std::int32_t flag = 1;
  std::memcpy(bytes.data() + 4 + 192, &flag, 4);
  const auto f = dir / "entropy.gadget";
  write_bytes(f, bytes);
  const std::string e = binary_error(f);
  EXPECT_NE(e.find("flag_entropy_instead_u = 1"), std::string::npos) << e;
}
