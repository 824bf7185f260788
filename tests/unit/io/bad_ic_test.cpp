// Reading damaged or inconsistent HDF5 ICs stops with a message that names
// the file, the dataset and the first bad particle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_util.hpp"
#include "mpsph/core/error.hpp"
#include "mpsph/io/hdf5.hpp"
#include "mpsph/io/snapshot.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_error(const fs::path& f, const mpsph::io::ReadOptions& opt = {}) {
  mpsph::ParticleStore r;
  try {
    mpsph::io::read_snapshot(f, r, opt);
  } catch (const mpsph::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& n) { return s.find(n) != std::string::npos; }

// Opens the written file for editing with the HDF5 C API.
mpsph::h5::Handle open_rw(const fs::path& f) {
  return mpsph::h5::Handle(H5Fopen(f.string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
}

TEST(BadInitialConditions, ValidFileReadsAndPassesValidation) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  mpsph::io::write_snapshot(dir / "ic.hdf5", s, {});
  EXPECT_EQ(read_error(dir / "ic.hdf5"), "");
  mpsph::ParticleStore r;
  EXPECT_NO_THROW(mpsph::io::read_initial_conditions(dir / "ic.hdf5", r));
  EXPECT_EQ(r.id(), s.id());
}

TEST(BadInitialConditions, MissingCoordinatesDataset) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  {
    auto h = open_rw(f);
    ASSERT_TRUE(h);
    ASSERT_GE(H5Ldelete(h.id(), "/PartType1/Coordinates", H5P_DEFAULT), 0);
  }
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "PartType1/Coordinates")) << e;
  EXPECT_TRUE(contains(e, "missing")) << e;
}

TEST(BadInitialConditions, CoordinatesWithTwoColumns) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  {
    auto h = open_rw(f);
    ASSERT_TRUE(h);
    ASSERT_GE(H5Ldelete(h.id(), "/PartType0/Coordinates", H5P_DEFAULT), 0);
    auto g = mpsph::h5::open_group(h.id(), "PartType0");
    const std::vector<double> xy(3 * 2, 1.0);
    mpsph::h5::write_dataset(g.id(), "Coordinates", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 3, 2, xy.data());
  }
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "PartType0/Coordinates")) << e;
  EXPECT_TRUE(contains(e, "(3,2)")) << e;
  EXPECT_TRUE(contains(e, "(3,3)")) << e;
}

TEST(BadInitialConditions, NanCoordinateNamesTheParticle) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  s.pos()[5][1] = std::numeric_limits<double>::quiet_NaN();  // type 1, ID 16
  s.pos()[6][0] = std::numeric_limits<double>::quiet_NaN();  // a later one: not the first
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "PartType1/Coordinates")) << e;
  EXPECT_TRUE(contains(e, "particle ID 16 ")) << e;
}

TEST(BadInitialConditions, DuplicateIdsNameTheSecondHolder) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  s.id()[7] = s.id()[1];  // a star (index 7) reuses the ID of gas particle 12
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "ParticleIDs")) << e;
  EXPECT_TRUE(contains(e, "particle ID 12 ")) << e;
  EXPECT_TRUE(contains(e, "PartType4")) << e;
}

TEST(BadInitialConditions, ZeroMassNamesTheParticle) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  s.mass()[4] = 0.0;  // type 1, ID 15
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "PartType1/Masses")) << e;
  EXPECT_TRUE(contains(e, "particle ID 15 ")) << e;
}

TEST(BadInitialConditions, NegativeInternalEnergyNamesTheParticle) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  s.get<double>("InternalEnergy")[2] = -1.0;  // gas, ID 13
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "PartType0/InternalEnergy")) << e;
  EXPECT_TRUE(contains(e, "particle ID 13 ")) << e;
}

TEST(BadInitialConditions, MissingInternalEnergyForGas) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  {
    auto h = open_rw(f);
    ASSERT_GE(H5Ldelete(h.id(), "/PartType0/InternalEnergy", H5P_DEFAULT), 0);
  }
  const std::string e = read_error(f);
  EXPECT_TRUE(contains(e, "PartType0/InternalEnergy")) << e;
  EXPECT_TRUE(contains(e, f.string())) << e;
}

TEST(BadInitialConditions, UnitsMismatchNamesBothSystems) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});  // default units: kpc, 1e10 Msun, km/s
  mpsph::Units run;
  run.length_cm = 3.085678e24;  // Mpc
  mpsph::io::ReadOptions opt;
  opt.expect_units = &run;
  const std::string e = read_error(f, opt);
  EXPECT_TRUE(contains(e, f.string())) << e;
  EXPECT_TRUE(contains(e, "3.08568e+21")) << e;
  EXPECT_TRUE(contains(e, "3.08568e+24")) << e;
  // The same units pass.
  const mpsph::Units same;
  opt.expect_units = &same;
  EXPECT_EQ(read_error(f, opt), "");
}

TEST(BadInitialConditions, MissingFileAndNonHdf5File) {
  mpsph_test::TempDir dir;
  EXPECT_TRUE(contains(read_error(dir / "nothing.hdf5"), "nothing.hdf5")) << read_error(dir / "nothing.hdf5");
  mpsph::ParticleStore r;
  EXPECT_THROW(mpsph::io::read_initial_conditions(dir / "nothing.hdf5", r), mpsph::Error);
}

}  // namespace

namespace {

// Rewrites /Header NumPart_ThisFile with `counts` stored as `type`.
template <class T>
void set_counts(const fs::path& f, const std::array<T, 6>& counts, hid_t type) {
  auto h = open_rw(f);
  auto hdr = mpsph::h5::open_group(h.id(), "Header");
  H5Adelete(hdr.id(), "NumPart_ThisFile");
  hsize_t six = 6;
  mpsph::h5::Handle space(H5Screate_simple(1, &six, nullptr), H5Sclose);
  mpsph::h5::Handle a(H5Acreate2(hdr.id(), "NumPart_ThisFile", type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5Awrite(a.id(), type, counts.data());
}

}  // namespace

// Issue 21: a count of 2^64-1 was trusted (SIGSEGV), -5 read as 0.
TEST(BadInitialConditions, HeaderCountsAreCheckedAgainstTheDatasets) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  set_counts<std::uint64_t>(f, {~std::uint64_t(0), 4, 0, 0, 2, 0}, H5T_NATIVE_UINT64);
  std::string e = read_error(f);
  EXPECT_TRUE(contains(e, "NumPart_ThisFile[0] = 9223372036854775807 but " + f.string() +
                              ":/PartType0/Coordinates has 3 rows")) << e;
  set_counts<std::int32_t>(f, {3, -5, 0, 0, 2, 0}, H5T_NATIVE_INT32);
  e = read_error(f);
  EXPECT_TRUE(contains(e, "NumPart_ThisFile[1] = -5 is negative")) << e;
  // A group with particles but a count of 0 would be dropped.
  set_counts<std::int32_t>(f, {3, 4, 0, 0, 0, 0}, H5T_NATIVE_INT32);
  e = read_error(f);
  EXPECT_TRUE(contains(e, f.string() + ":/PartType4 holds 2 particles but")) << e;
}

TEST(BadInitialConditions, MetallicityIsReadAndRangeChecked) {
  mpsph_test::TempDir dir;
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  auto& z = s.add<double>("Metallicity", mpsph::Family::Gas);
  std::fill(z.begin(), z.end(), 0.02);
  const auto f = dir / "ic.hdf5";
  mpsph::io::write_snapshot(f, s, {});
  mpsph::io::ReadOptions ic;
  ic.read_all_fields = false;  // as the Simulation reads ICs
  mpsph::ParticleStore r;
  mpsph::io::read_snapshot(f, r, ic);
  ASSERT_TRUE(r.has("Metallicity"));
  EXPECT_FLOAT_EQ(float(r.get<double>("Metallicity")[1]), 0.02f);
  z[1] = 5.0;
  mpsph::io::write_snapshot(f, s, {});
  const std::string e = read_error(f, ic);
  EXPECT_TRUE(contains(e, "PartType0/Metallicity: particle ID 12 at (")) << e;
  EXPECT_TRUE(contains(e, "has Z = 5")) << e;
}

TEST(BadInitialConditions, ValuesBeyondFloat32AreRejected) {
  mpsph::ParticleStore s;
  mpsph_test::make_snapshot_store(s);
  s.vel()[4][2] = 1e300;  // type 1, ID 15
  // (written as float32 this would already be inf: check the store itself)
  const std::string where = "store";
  try {
    mpsph::io::validate_particles(s, where);
    ADD_FAILURE() << "1e300 accepted";
  } catch (const mpsph::Error& e) {
    EXPECT_TRUE(contains(e.what(), "store: PartType1/Velocities: particle ID 15 at (")) << e.what();
    EXPECT_TRUE(contains(e.what(), "must be finite, |x| <= 1e+37")) << e.what();
  }
}
