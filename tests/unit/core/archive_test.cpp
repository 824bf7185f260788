// Checkpoint archives (core/archive.hpp): round trip, and every kind of
// damaged file is refused with the file and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "mpsph/core/archive.hpp"
#include "mpsph/core/particles.hpp"

using namespace mpsph;

namespace {

// One folder per process, removed when the tests end.
struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("archive_test." + std::to_string(::getpid()));
  ~TempDir() { std::filesystem::remove_all(path); }
};

std::filesystem::path temp_file(const std::string& name) {
  static TempDir dir;
  std::filesystem::create_directories(dir.path);
  return dir.path / name;
}

void write_sample(const std::filesystem::path& p) {
  ArchiveWriter a;
  a.put("x", 1.5);
  a.put_vector("v", std::vector<std::uint32_t>{1, 2, 3});
  a.put_string("s", "hello");
  a.put_vector("empty", std::vector<double>{});
  a.commit(p);
}

void flip_byte(const std::filesystem::path& p, std::streamoff at, char value) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(at);
  f.put(value);
}

std::string error_of(const std::filesystem::path& p) {
  try {
    ArchiveReader r(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Archive, RoundTripKeepsEverySection) {
  const auto p = temp_file("ok.ckpt");
  write_sample(p);
  EXPECT_FALSE(std::filesystem::exists(p.string() + ".tmp"));
  const ArchiveReader r(p);
  EXPECT_EQ(r.get<double>("x"), 1.5);
  EXPECT_EQ(r.get_vector<std::uint32_t>("v"), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(r.get_string("s"), "hello");
  EXPECT_TRUE(r.get_vector<double>("empty").empty());
  EXPECT_FALSE(r.has("missing"));
  EXPECT_THROW(r.get<double>("missing"), Error);
  EXPECT_THROW(r.get<float>("x"), Error);  // wrong size
}

TEST(Archive, DamagedFilesAreRefusedWithTheReason) {
  const auto p = temp_file("bad.ckpt");
  write_sample(p);
  const auto size = std::filesystem::file_size(p);

  std::filesystem::resize_file(p, size - 3);
  EXPECT_NE(error_of(p).find("truncated"), std::string::npos) << error_of(p);
  EXPECT_NE(error_of(p).find(p.string()), std::string::npos);

  write_sample(p);
  flip_byte(p, 40, 'Z');  // inside the payload
  EXPECT_NE(error_of(p).find("checksum mismatch"), std::string::npos) << error_of(p);

  write_sample(p);
  flip_byte(p, 8, 9);  // format version
  EXPECT_NE(error_of(p).find("format version 9"), std::string::npos) << error_of(p);

  write_sample(p);
  flip_byte(p, 0, 'X');
  EXPECT_NE(error_of(p).find("not an mpsph checkpoint"), std::string::npos) << error_of(p);

  std::ofstream(p) << "short";
  EXPECT_NE(error_of(p).find("truncated"), std::string::npos) << error_of(p);
  EXPECT_NE(error_of(temp_file("absent")).find("cannot open"), std::string::npos);
}

TEST(Archive, ParticleStoreRoundTripsBitForBitAndRefusesOtherFields) {
  ParticleStore s;
  s.add<double>("Density", Family::Gas);
  s.reset({3, 2, 0, 0, 1, 0});
  for (std::size_t i = 0; i < s.size(); ++i) s.pos()[i] = {0.1 * double(i), 1.0 / 3.0, -2.0};
  s.get<double>("Density")[2] = 7.25;
  ArchiveWriter a;
  s.save(a, "store/");
  const auto p = temp_file("store.ckpt");
  a.commit(p);
  const ArchiveReader r(p);

  ParticleStore t;
  t.add<double>("Density", Family::Gas);
  t.load(r, "store/");
  EXPECT_EQ(t.counts(), s.counts());
  EXPECT_EQ(t.pos(), s.pos());
  EXPECT_EQ(t.get<double>("Density"), s.get<double>("Density"));

  ParticleStore u;  // a run with another module set
  u.add<double>("Density", Family::Gas);
  u.add<double>("Metallicity", Family::Gas);
  try {
    u.load(r, "store/");
    FAIL() << "a store with other fields was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Metallicity"), std::string::npos) << e.what();
  }
}
