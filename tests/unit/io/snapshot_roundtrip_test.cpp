// HDF5 snapshots: write -> read gives back every column at the precision of
// its on-disk type, a second round trip is bit-exact, header and units are right;
// with h != 1 the file holds h-free values (spec 1.1) and the reader restores
// the internal ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io_test_util.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/io/fields.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace {

using mpsph::Family;
using mpsph::ParticleStore;
using mpsph_test::as_f32;

// h = 1: stored = internal, so the round trip is exact at the disk precision.
mpsph::io::SnapshotInfo info_for_test(double hubble = 1.0) {
  mpsph::io::SnapshotInfo info;
  info.time = 0.123456789;
  info.box_size = 25.0;
  info.units.hubble = hubble;
  return info;
}

TEST(SnapshotRoundTrip, EveryColumnComesBackAtItsDiskPrecision) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto file = dir / "snap_000.hdf5";
  mpsph::io::write_snapshot(file, s, info_for_test());

  ParticleStore r;
  mpsph::io::ReadOptions opt;
  opt.read_all_fields = true;
  const auto info = mpsph::io::read_snapshot(file, r, opt);
  EXPECT_EQ(info.time, 0.123456789);
  EXPECT_EQ(info.box_size, 25.0);
  EXPECT_EQ(info.units.hubble, 1.0);
  ASSERT_EQ(r.counts(), s.counts());
  EXPECT_EQ(r.id(), s.id());
  EXPECT_EQ(r.type(), s.type());
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.pos()[i][k], s.pos()[i][k]) << i;          // float64 on disk
      EXPECT_EQ(r.vel()[i][k], as_f32(s.vel()[i][k])) << i;  // float32
    }
    EXPECT_EQ(r.mass()[i], as_f32(s.mass()[i])) << i;
  }
  for (const char* name : {"InternalEnergy", "Density", "SmoothingLength", "Entropy"}) {
    ASSERT_TRUE(r.has(name)) << name;
    const auto& a = s.get<double>(name);
    const auto& b = r.get<double>(name);
    ASSERT_EQ(b.size(), a.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(b[i], as_f32(a[i])) << name << " " << i;
  }
  ASSERT_TRUE(r.has("StellarFormationTime"));
  ASSERT_TRUE(r.has("InitialMass"));
  for (std::size_t j = 0; j < s.n_star(); ++j) {
    EXPECT_EQ(r.get<double>("StellarFormationTime")[j], as_f32(s.get<double>("StellarFormationTime")[j]));
    EXPECT_EQ(r.get<double>("InitialMass")[j], s.get<double>("InitialMass")[j]);  // float64 on disk
  }
  EXPECT_FALSE(r.has("Potential"));  // not in the file, so not created
}

// Byte comparison of two columns of any type.
bool same_bytes(const mpsph::ColumnBase& a, const mpsph::ColumnBase& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  std::vector<std::byte> x(a.bytes_per_entry()), y(b.bytes_per_entry());
  for (std::size_t i = 0; i < a.size(); ++i) {
    a.pack(i, x.data());
    b.pack(i, y.data());
    if (x != y) return false;
  }
  return true;
}

TEST(SnapshotRoundTrip, SecondWriteReadIsBitIdentical) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  mpsph::io::write_snapshot(dir / "a.hdf5", s, info_for_test());
  ParticleStore r1, r2;
  mpsph::io::read_snapshot(dir / "a.hdf5", r1);
  mpsph::io::write_snapshot(dir / "b.hdf5", r1, info_for_test());
  mpsph::io::read_snapshot(dir / "b.hdf5", r2);
  const auto c1 = r1.columns();
  ASSERT_EQ(c1.size(), r2.columns().size());
  for (const auto* c : c1) {
    const mpsph::ColumnBase* d = nullptr;
    for (const auto* e : r2.columns())
      if (e->name() == c->name()) d = e;
    ASSERT_NE(d, nullptr) << c->name();
    EXPECT_TRUE(same_bytes(*c, *d)) << c->name();
  }
}

TEST(SnapshotRoundTrip, HeaderAndUnitsAttributes) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto file = dir / "snap.hdf5";
  mpsph::io::write_snapshot(file, s, info_for_test(0.7));

  auto f = mpsph::h5::open_file(file.string());
  auto hdr = mpsph::h5::open_group(f.id(), "Header");
  EXPECT_EQ(mpsph::h5::attr_uints(hdr.id(), "NumPart_ThisFile"), (std::vector<std::uint64_t>{3, 4, 0, 0, 2, 0}));
  EXPECT_EQ(mpsph::h5::attr_uints(hdr.id(), "NumPart_Total"), (std::vector<std::uint64_t>{3, 4, 0, 0, 2, 0}));
  EXPECT_EQ(mpsph::h5::attr_doubles(hdr.id(), "MassTable"), std::vector<double>(6, 0.0));
  // h-free: code time / h, box / h; Time_GYR = physical time in Julian Gyr
  EXPECT_EQ(mpsph::h5::attr_double(hdr.id(), "Time"), 0.123456789 / 0.7);
  EXPECT_EQ(mpsph::h5::attr_double(hdr.id(), "BoxSize"), 25.0 / 0.7);
  EXPECT_EQ(mpsph::h5::attr_double(hdr.id(), "HubbleParam"), 0.7);
  EXPECT_NEAR(mpsph::h5::attr_double(hdr.id(), "Time_GYR"), 0.123456789 / 0.7 * 3.085678e16 / 3.15576e16, 1e-15);
  EXPECT_EQ(mpsph::h5::attr_string(hdr.id(), "SnapshotSpecVersion"), "1.1");
  EXPECT_EQ(mpsph::h5::attr_int(hdr.id(), "NumFilesPerSnapshot"), 1);

  auto units = mpsph::h5::open_group(f.id(), "Units");
  const auto names = mpsph::h5::attr_names(units.id());
  EXPECT_EQ(names.size(), 7u);
  const mpsph::Units u;
  EXPECT_EQ(mpsph::h5::attr_double(units.id(), "UnitLength_in_cm"), u.length_cm);
  EXPECT_EQ(mpsph::h5::attr_double(units.id(), "UnitMass_in_g"), u.mass_g);
  EXPECT_EQ(mpsph::h5::attr_double(units.id(), "UnitVelocity_in_cm_per_s"), u.velocity_cm_s);
  EXPECT_EQ(mpsph::h5::attr_double(units.id(), "UnitTime_in_s"), u.time_s());
  EXPECT_TRUE(mpsph::h5::exists(f.id(), "Config"));
  EXPECT_TRUE(mpsph::h5::exists(f.id(), "Parameters"));

  // Groups only for the types present, each dataset with the table's shape.
  EXPECT_TRUE(mpsph::h5::exists(f.id(), "PartType0"));
  EXPECT_TRUE(mpsph::h5::exists(f.id(), "PartType1"));
  EXPECT_FALSE(mpsph::h5::exists(f.id(), "PartType2"));
  EXPECT_TRUE(mpsph::h5::exists(f.id(), "PartType4"));
  auto g4 = mpsph::h5::open_group(f.id(), "PartType4");
  EXPECT_EQ(mpsph::h5::dataset_shape(g4.id(), "Coordinates").n, 2u);
  EXPECT_EQ(mpsph::h5::dataset_shape(g4.id(), "Coordinates").cols, 3u);
  EXPECT_EQ(mpsph::h5::dataset_shape(g4.id(), "InitialMass").cols, 0u);
  EXPECT_FALSE(mpsph::h5::exists(g4.id(), "Density"));
  auto g0 = mpsph::h5::open_group(f.id(), "PartType0");
  EXPECT_FALSE(mpsph::h5::exists(g0.id(), "StellarFormationTime"));
  // Star IDs are the last two of the store.
  std::vector<std::uint64_t> ids(2);
  mpsph::h5::read_dataset(g4.id(), "ParticleIDs", H5T_NATIVE_UINT64, ids.data());
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{18, 19}));
}

// h = 0.7: stored = internal x h^hexp with every h-exponent written 0, so that
// value x CGSConversionFactor is physical (what yt and pynbody read); Temperature
// is written for the gas; the reader gives back the internal values.
TEST(SnapshotRoundTrip, NonComovingFilesStoreHFreeValues) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const double h = 0.7;
  const auto file = dir / "snap_000.hdf5";
  mpsph::io::write_snapshot(file, s, info_for_test(h));
  {
    auto f = mpsph::h5::open_file(file.string());
    auto g0 = mpsph::h5::open_group(f.id(), "PartType0");
    auto g4 = mpsph::h5::open_group(f.id(), "PartType4");
    std::vector<double> x(9), m(3), rho(3), hsml(3), A(3), temp(3), tform(2), m0(2);
    mpsph::h5::read_dataset(g0.id(), "Coordinates", H5T_NATIVE_DOUBLE, x.data());
    mpsph::h5::read_dataset(g0.id(), "Masses", H5T_NATIVE_DOUBLE, m.data());
    mpsph::h5::read_dataset(g0.id(), "Density", H5T_NATIVE_DOUBLE, rho.data());
    mpsph::h5::read_dataset(g0.id(), "SmoothingLength", H5T_NATIVE_DOUBLE, hsml.data());
    mpsph::h5::read_dataset(g0.id(), "Entropy", H5T_NATIVE_DOUBLE, A.data());
    mpsph::h5::read_dataset(g0.id(), "Temperature", H5T_NATIVE_DOUBLE, temp.data());
    mpsph::h5::read_dataset(g4.id(), "StellarFormationTime", H5T_NATIVE_DOUBLE, tform.data());
    mpsph::h5::read_dataset(g4.id(), "InitialMass", H5T_NATIVE_DOUBLE, m0.data());
    const mpsph::Units units;
    // the writer's internal / h^-hexp
    const double c_len = std::pow(h, 1.0), c_rho = std::pow(h, -2.0), c_ent = std::pow(h, -2 * (1 - 5.0 / 3.0));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(x[3 * i], s.pos()[i][0] / c_len);
      EXPECT_EQ(m[i], as_f32(s.mass()[i] / c_len));
      EXPECT_EQ(rho[i], as_f32(s.get<double>("Density")[i] / c_rho));
      EXPECT_EQ(hsml[i], as_f32(s.get<double>("SmoothingLength")[i] / c_len));
      EXPECT_EQ(A[i], as_f32(s.get<double>("Entropy")[i] / c_ent));
      EXPECT_EQ(temp[i], as_f32(units.gas_temperature(s.get<double>("InternalEnergy")[i])));
      EXPECT_NEAR(x[3 * i], s.pos()[i][0] / 0.7, 1e-15 * std::abs(x[3 * i]));
      EXPECT_NEAR(rho[i], s.get<double>("Density")[i] * 0.49, 1e-7 * rho[i]);
    }
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(tform[j], as_f32(s.get<double>("StellarFormationTime")[j] / c_len));
      EXPECT_EQ(m0[j], s.get<double>("InitialMass")[j] / c_len);
    }
    for (const char* name : {"Coordinates", "Masses", "Density", "Entropy", "Temperature"}) {
      auto d = mpsph::h5::Handle(H5Dopen2(g0.id(), name, H5P_DEFAULT), H5Dclose);
      EXPECT_EQ(mpsph::h5::attr_double(d.id(), "h-scale-exponent"), 0.0) << name;
      EXPECT_EQ(mpsph::h5::attr_double(d.id(), "h_scaling"), 0.0) << name;
      EXPECT_EQ(mpsph::h5::attr_double(d.id(), "aexp-scale-exponent"), 0.0) << name;
    }
  }
  ParticleStore r;
  mpsph::io::ReadOptions opt;
  const mpsph::Units run = info_for_test(h).units;
  opt.expect_units = &run;
  const auto info = mpsph::io::read_snapshot(file, r, opt);
  EXPECT_NEAR(info.time, 0.123456789, 1e-15);
  EXPECT_NEAR(info.box_size, 25.0, 1e-13);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.pos()[i][k], s.pos()[i][k], 4e-16 * std::abs(s.pos()[i][k])) << i;
    EXPECT_NEAR(r.mass()[i], s.mass()[i], 1.2e-7 * s.mass()[i]) << i;
  }
  for (const char* name : {"Density", "SmoothingLength", "Entropy"})
    for (std::size_t i = 0; i < s.n_gas(); ++i)
      EXPECT_NEAR(r.get<double>(name)[i], s.get<double>(name)[i], 1.2e-7 * s.get<double>(name)[i]) << name;
  for (std::size_t j = 0; j < s.n_star(); ++j)
    EXPECT_NEAR(r.get<double>("StellarFormationTime")[j], s.get<double>("StellarFormationTime")[j],
                1.2e-7 * s.get<double>("StellarFormationTime")[j]);
}

// Restart from an h-free snapshot and write it again: the same stored bits
// (the writer divides by the factor the reader multiplies by).
TEST(SnapshotRoundTrip, HFreeRewriteIsBitIdentical) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  mpsph::io::write_snapshot(dir / "a.hdf5", s, info_for_test(0.7));
  ParticleStore r1, r2;
  mpsph::io::read_snapshot(dir / "a.hdf5", r1);
  mpsph::io::write_snapshot(dir / "b.hdf5", r1, info_for_test(0.7));
  mpsph::io::read_snapshot(dir / "b.hdf5", r2);
  for (const auto* c : r1.columns()) {
    const mpsph::ColumnBase* d = nullptr;
    for (const auto* e : r2.columns())
      if (e->name() == c->name()) d = e;
    ASSERT_NE(d, nullptr) << c->name();
    EXPECT_TRUE(same_bytes(*c, *d)) << c->name();
  }
}

// An h-free file read into a run of another h would change its particles: refused.
TEST(SnapshotRoundTrip, OtherHubbleParamIsRefused) {
  mpsph_test::TempDir dir;
  ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto file = dir / "ics.hdf5";
  mpsph::io::write_snapshot(file, s, info_for_test(1.0));
  ParticleStore r;
  mpsph::io::ReadOptions opt;
  const mpsph::Units run = info_for_test(0.7).units;
  opt.expect_units = &run;
  try {
    mpsph::io::read_snapshot(file, r, opt);
    FAIL() << "no error";
  } catch (const mpsph::Error& e) {
    EXPECT_NE(std::string(e.what()).find("HubbleParam 1 differs from the run's 0.7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mpsph-ic --hubble 0.7"), std::string::npos) << e.what();
  }
}

}  // namespace
