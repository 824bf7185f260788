// Output times from the parameter file: TimeMax ends the run whatever the
// snapshot keys say.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "mpsph/core/error.hpp"

#include "mpsph/sim/outputs.hpp"
#include "mpsph/sim/parameter_table.hpp"

using namespace mpsph;
using namespace mpsph::sim;

namespace {
ParameterSet params(const std::string& keys) {
  return ParameterSet::parse_text("InitCondFile ics.hdf5\nOutputDir out\n" + keys, "test.param", parameter_registry());
}
OutputSchedule schedule(const std::string& keys) { return OutputSchedule::from_params(params(keys)); }

// The error of building the schedule and the statistics times ("" if none).
std::string schedule_error(const std::string& keys) {
  try {
    const ParameterSet p = params(keys);
    OutputSchedule::from_params(p);
    statistics_times(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& n) { return s.find(n) != std::string::npos; }

// An output list in a fresh file; returns its path.
std::string output_list(const std::string& text) {
  const auto f = std::filesystem::temp_directory_path() / ("mpsph_output_list_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(f) << text;
  return f.string();
}
}  // namespace

TEST(OutputSchedule, IntervalSnapshotsThenTimeMax) {
  const auto s = schedule("TimeMax 1.0\nTimeBetSnapshot 0.25\nTimeOfFirstSnapshot 0.5\n");
  EXPECT_EQ(s.times(), (std::vector<double>{0.5, 0.75, 1.0}));
}

TEST(OutputSchedule, FirstSnapshotAfterTimeMaxIsNotWritten) {
  // A paper series shortened for a test: the run must still end at TimeMax.
  for (const char* dt : {"0", "0.01"}) {
    const auto s = schedule(std::string("TimeMax 0.6\nTimeOfFirstSnapshot 0.8793\nTimeBetSnapshot ") + dt + "\n");
    ASSERT_EQ(s.times().size(), 1u) << "TimeBetSnapshot " << dt;
    EXPECT_DOUBLE_EQ(s.times().back(), 0.6) << "TimeBetSnapshot " << dt;
  }
}

TEST(OutputSchedule, SingleSnapshotAtItsTime) {
  const auto s = schedule("TimeMax 1.0\nTimeOfFirstSnapshot 0.3\nTimeBetSnapshot 0\n");
  EXPECT_EQ(s.times(), (std::vector<double>{0.3, 1.0}));
}

// TimeBegin 1 + 1e-17 is 1: the old loop `for (t = t0 + ds; t < t1; t += ds)`
// never advanced and filled memory until bad_alloc.
TEST(OutputSchedule, IntervalBelowTheTimeResolutionIsAnError) {
  const std::string e = schedule_error("TimeBegin 1\nTimeMax 2\nTimeBetStatistics 1e-17\n");
  EXPECT_TRUE(contains(e, "test.param:5: TimeBetStatistics: 1e-17 is below the resolution")) << e;
  // 1e-300 overflowed the count to a negative long: one snapshot, silently.
  const std::string f = schedule_error("TimeMax 1\nTimeBetSnapshot 1e-300\n");
  EXPECT_TRUE(contains(f, "test.param:4: TimeBetSnapshot: 1e-300 is below the resolution")) << f;
}

TEST(OutputSchedule, NumberOfOutputTimesIsCappedBeforeAnyListIsBuilt) {
  const std::string e = schedule_error("TimeMax 0.02\nTimeBetStatistics 1e-7\n");
  EXPECT_TRUE(contains(e, "TimeBetStatistics: 1e-07 gives 200000 output times between 0 and 0.02; at most 10000")) << e;
  const std::string f = schedule_error("TimeMax 1\nTimeBetSnapshot 1e-5\n");
  EXPECT_TRUE(contains(f, "TimeBetSnapshot: 1e-05 gives 100001 output times")) << f;
  // The cap itself is allowed: 10000 statistics times between 0 and 1.
  EXPECT_EQ(schedule_error("TimeMax 1.00005\nTimeBetStatistics 1e-4\n"), "");
  EXPECT_EQ(statistics_times(params("TimeMax 1.00005\nTimeBetStatistics 1e-4\n")).size(), 10000u);
}

TEST(OutputSchedule, StatisticsTimesLieStrictlyBetweenBeginAndEnd) {
  const auto t = statistics_times(params("TimeBegin 1\nTimeMax 2\nTimeBetStatistics 0.25\n"));
  EXPECT_EQ(t, (std::vector<double>{1.25, 1.5, 1.75}));
}

TEST(OutputSchedule, OutputListLinesAreOneExactTimeEach) {
  const std::string good = output_list("% times\n0.25\n\n0.5 # half\n");
  EXPECT_EQ(schedule("TimeMax 1\nOutputListOn 1\nOutputListFilename " + good + "\n").times(),
            (std::vector<double>{0.25, 0.5, 1.0}));
  const std::string garbage = output_list("0.25\n0.005abc\n");
  std::string e = schedule_error("TimeMax 1\nOutputListOn 1\nOutputListFilename " + garbage + "\n");
  EXPECT_TRUE(contains(e, garbage + ":2: not a time: '0.005abc'")) << e;
  const std::string two = output_list("0.25 0.5\n");
  e = schedule_error("TimeMax 1\nOutputListOn 1\nOutputListFilename " + two + "\n");
  EXPECT_TRUE(contains(e, two + ":1: one time per line ('0.5' after '0.25')")) << e;
  const std::string hex = output_list("0x1p-2\n");
  e = schedule_error("TimeMax 1\nOutputListOn 1\nOutputListFilename " + hex + "\n");
  EXPECT_TRUE(contains(e, hex + ":1: not a time: '0x1p-2'")) << e;
  std::filesystem::remove(good);
}
