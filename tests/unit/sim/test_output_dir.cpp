// The output folder rule (docs/running.md): another run's outputs are
// refused unless --overwrite, the ICs are never written over, temporaries of
// killed writes are removed, and the checks themselves change nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "mpsph/core/error.hpp"
#include "mpsph/sim/output_dir.hpp"

using namespace mpsph;
using namespace mpsph::sim;
namespace fs = std::filesystem;

namespace {

struct Folder {
  fs::path root;
  Folder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root = fs::temp_directory_path() / ("mpsph_outdir_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  void write(const fs::path& rel, const std::string& text) const {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  }
  RunFiles files(const std::string& sub = "out") const { return {root / sub, "snapshot", {"energy.txt", "info.txt"}}; }
};

std::string check_error(const RunFiles& f, const fs::path& ic, bool overwrite) {
  try {
    check_output_dir(f, ic, overwrite, "p.param:2: OutputDir");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& n) { return s.find(n) != std::string::npos; }

}  // namespace

TEST(OutputDir, RecognisesTheNamesARunWrites) {
  const RunFiles f{"out", "snap", {"energy.txt"}};
  for (const char* yes : {"snap_000.hdf5", "snap_1234.hdf5", "snap_001.hdf5.bak", "snap_002.hdf5.tmp.4711",
                          "crash_step17.hdf5", "crash_step3_rank2.hdf5", "energy.txt"})
    EXPECT_TRUE(f.is_output(yes)) << yes;
  for (const char* no : {"ics.hdf5", "snap_x.hdf5", "snapshot_000.hdf5", "snap_000.hdf5.tmp.", "notes.txt",
                         "snap_.hdf5", "crash_step.hdf5", "energy.txt.old"})
    EXPECT_FALSE(f.is_output(no)) << no;
}

TEST(OutputDir, AFreshOrEmptyFolderIsAccepted) {
  Folder d;
  EXPECT_EQ(check_error(d.files("new/deeper"), d.root / "ics.hdf5", false), "");
  EXPECT_FALSE(fs::exists(d.root / "new")) << "a check must not create the folder";
  fs::create_directories(d.root / "out");
  d.write("out/ics.hdf5", "ICs");
  d.write("out/notes.txt", "mine");
  EXPECT_EQ(check_error(d.files(), d.root / "out/ics.hdf5", false), "");
}

TEST(OutputDir, AnotherRunsOutputsAreRefusedUnlessOverwrite) {
  Folder d;
  d.write("out/snapshot_000.hdf5", "old");
  d.write("out/energy.txt", "old");
  const std::string e = check_error(d.files(), d.root / "ics.hdf5", false);
  EXPECT_TRUE(contains(e, "p.param:2: OutputDir: '" + (d.root / "out").string() +
                              "' holds another run's outputs (energy.txt, snapshot_000.hdf5)")) << e;
  EXPECT_TRUE(contains(e, "--overwrite")) << e;
  EXPECT_EQ(check_error(d.files(), d.root / "ics.hdf5", true), "");
  // The check changed nothing; the start with --overwrite removes exactly the outputs.
  d.write("out/notes.txt", "mine");
  EXPECT_TRUE(fs::exists(d.root / "out/snapshot_000.hdf5"));
  const auto removed = prepare_output_dir(d.files(), true);
  EXPECT_EQ(removed, (std::vector<std::string>{"energy.txt", "snapshot_000.hdf5"}));
  EXPECT_TRUE(fs::exists(d.root / "out/notes.txt"));
  EXPECT_FALSE(fs::exists(d.root / "out/energy.txt"));
}

TEST(OutputDir, InitialConditionsUnderAnOutputNameAreRefusedEvenWithOverwrite) {
  Folder d;
  d.write("out/snapshot_000.hdf5", "the ICs");
  for (bool overwrite : {false, true}) {
    const std::string e = check_error(d.files(), d.root / "out/../out/snapshot_000.hdf5", overwrite);
    EXPECT_TRUE(contains(e, "lie in OutputDir under a name this run writes")) << e;
  }
}

TEST(OutputDir, AFileOrAnUnwritablePlaceIsRefused) {
  Folder d;
  d.write("afile", "x");
  std::string e = check_error(d.files("afile"), d.root / "ics.hdf5", false);
  EXPECT_TRUE(contains(e, "p.param:2: OutputDir: '" + (d.root / "afile").string() + "' exists and is not a folder")) << e;
  e = check_error(d.files("afile/out"), d.root / "ics.hdf5", false);
  EXPECT_TRUE(contains(e, "is not a folder")) << e;
  const RunFiles proc{"/proc/mpsph-test/out", "snapshot", {}};
  e = check_error(proc, d.root / "ics.hdf5", false);
  EXPECT_TRUE(contains(e, "p.param:2: OutputDir: cannot create '/proc/mpsph-test/out'")) << e;
}

TEST(OutputDir, TemporariesOfKilledWritesAreRemovedAtTheStartOnly) {
  Folder d;
  d.write("out/snapshot_004.hdf5.tmp.99999999", "half");                          // no such process
  d.write("out/snapshot_005.hdf5.tmp." + std::to_string(::getpid()), "writing");  // a live writer
  // A stale temporary is not another run's output; a live one is.
  const std::string e = check_error(d.files(), d.root / "ics.hdf5", false);
  EXPECT_TRUE(contains(e, "snapshot_005.hdf5.tmp.")) << e;
  EXPECT_FALSE(contains(e, "snapshot_004")) << e;
  fs::remove(d.root / ("out/snapshot_005.hdf5.tmp." + std::to_string(::getpid())));
  EXPECT_EQ(check_error(d.files(), d.root / "ics.hdf5", false), "");
  EXPECT_TRUE(fs::exists(d.root / "out/snapshot_004.hdf5.tmp.99999999"));
  EXPECT_EQ(prepare_output_dir(d.files(), false), (std::vector<std::string>{"snapshot_004.hdf5.tmp.99999999"}));
  EXPECT_TRUE(fs::is_empty(d.root / "out"));
}
