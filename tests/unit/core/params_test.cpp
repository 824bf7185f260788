// Parameter files: parsing, validation and the collected error report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "mpsph/core/error.hpp"
#include "mpsph/core/params.hpp"
#include "mpsph/sim/parameter_table.hpp"

namespace {

using mpsph::ParameterRegistry;
using mpsph::ParameterSet;
using mpsph::ParamSpec;
using mpsph::ParamType;

ParamSpec spec(const std::string& name, ParamType t, std::optional<std::string> def, double lo = -1e300,
               double hi = 1e300) {
  ParamSpec s = mpsph::param::num(name.c_str(), t, std::move(def), lo, hi, "", "", "test");
  s.help = "help for " + name;
  return s;
}

// A registry with one key of every kind.
ParameterRegistry small_registry() {
  ParameterRegistry r;
  r.add(spec("NumThings", ParamType::Int, std::string("4"), 1, 10));
  r.add(spec("Ratio", ParamType::Double, std::string("0.5"), 0, 1));
  r.add(spec("Switch", ParamType::Bool, std::string("0"), 0, 1));
  ParamSpec e = spec("Mode", ParamType::Enum, std::string("fast"));
  e.choices = {"fast", "slow"};
  r.add(e);
  r.add(spec("InputFile", ParamType::Path, std::nullopt));
  r.add(spec("Label", ParamType::String, std::string("snap")));
  return r;
}

// Parses and returns the error text ("" if parsing succeeded).
std::string parse_error(const std::string& text, const ParameterRegistry& reg) {
  try {
    ParameterSet::parse_text(text, "run.param", reg);
  } catch (const mpsph::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

std::filesystem::path fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto d = std::filesystem::temp_directory_path() /
           ("mpsph_core_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(ParameterFile, ValidFileGivesTypedValuesAndFillsDefaults) {
  const auto reg = small_registry();
  const auto ps = ParameterSet::parse_text(
      "% a comment line\n"
      "NumThings   7      % trailing comment\n"
      "\n"
      "   Ratio 0.25\n"
      "Switch 1\n"
      "Mode slow\n"
      "InputFile /data/ic.hdf5\n",
      "run.param", reg);
  EXPECT_EQ(ps.get_int("NumThings"), 7);
  EXPECT_DOUBLE_EQ(ps.get_double("Ratio"), 0.25);
  EXPECT_TRUE(ps.get_bool("Switch"));
  EXPECT_EQ(ps.get_string("Mode"), "slow");
  EXPECT_EQ(ps.get_string("InputFile"), "/data/ic.hdf5");
  EXPECT_EQ(ps.get_string("Label"), "snap");  // default
  EXPECT_TRUE(ps.was_set("NumThings"));
  EXPECT_FALSE(ps.was_set("Label"));
  ASSERT_EQ(ps.values().size(), reg.specs().size());
  EXPECT_EQ(ps.values().at("Label"), "snap");
  EXPECT_EQ(ps.source(), "run.param");
}

TEST(ParameterFile, PercentStartsACommentAnywhere) {
  const auto reg = small_registry();
  const auto ps = ParameterSet::parse_text("InputFile a.h5%NumThings 9\n%Ratio 2\nRatio 0.1%0.9\n", "x", reg);
  EXPECT_EQ(ps.get_string("InputFile"), "a.h5");
  EXPECT_EQ(ps.get_int("NumThings"), 4);
  EXPECT_DOUBLE_EQ(ps.get_double("Ratio"), 0.1);
}

TEST(ParameterFile, UnknownKeyNamesFileLineAndKey) {
  const std::string e = parse_error("InputFile a\nBogusKey 3\n", small_registry());
  EXPECT_TRUE(contains(e, "run.param:2: BogusKey: unknown parameter")) << e;
}

TEST(ParameterFile, DuplicatedKeyNamesTheFirstLine) {
  const std::string e = parse_error("InputFile a\nRatio 0.1\n\nRatio 0.2\n", small_registry());
  EXPECT_TRUE(contains(e, "run.param:4: Ratio: duplicated")) << e;
  EXPECT_TRUE(contains(e, "line 2")) << e;
}

TEST(ParameterFile, MalformedNumbersAreRejected) {
  const auto reg = small_registry();
  std::string e = parse_error("InputFile a\nRatio 0.3x\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Ratio: '0.3x' is not a number")) << e;
  e = parse_error("InputFile a\nNumThings 2.5\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: NumThings: '2.5' is not an integer")) << e;
  e = parse_error("InputFile a\nRatio nan\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Ratio:")) << e;
}

// strtod and strtol take more than a parameter file means: hex ("0x20" is
// 32 to strtod), inf, nan, exponent-less "1e", values that over- or underflow.
TEST(ParameterFile, OnlyPlainDecimalNumbersAreAccepted) {
  const auto reg = small_registry();
  for (const char* bad : {"0x20", "0X1p-2", "inf", "-infinity", "nan", "1e", "1e+", ".", "+", "0.3 x", "1e400",
                          "1e-400", "0.5abc"}) {
    const std::string e = parse_error(std::string("InputFile a\nRatio ") + bad + "\n", reg);
    EXPECT_TRUE(contains(e, "run.param:2: Ratio:")) << bad << ": " << e;
  }
  for (const char* bad : {"0x8", "010x", "5abc", "+", "-", "1e3", "99999999999999999999"}) {
    const std::string e = parse_error(std::string("InputFile a\nNumThings ") + bad + "\n", reg);
    EXPECT_TRUE(contains(e, "run.param:2: NumThings:")) << bad << ": " << e;
  }
  for (const char* good : {"0.5", ".5", "5e-1", "+0.5", "0.5E0", "50.e-2"}) {
    double x = 0;
    EXPECT_TRUE(mpsph::parse_decimal(good, x)) << good;
    EXPECT_DOUBLE_EQ(x, 0.5) << good;
  }
  long n = 0;
  EXPECT_TRUE(mpsph::parse_integer("+7", n));
  EXPECT_EQ(n, 7);
  EXPECT_TRUE(mpsph::parse_integer("007", n));
  EXPECT_EQ(n, 7);
}

TEST(ParameterFile, OutOfRangeValuesAreRejectedAndBoundsInclusive) {
  const auto reg = small_registry();
  std::string e = parse_error("InputFile a\nNumThings 11\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: NumThings: value 11 is outside the allowed range [1, 10]")) << e;
  e = parse_error("InputFile a\nRatio -0.01\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Ratio: value -0.01 is outside the allowed range [0, 1]")) << e;
  EXPECT_EQ(parse_error("InputFile a\nNumThings 10\nRatio 1\n", reg), "");
  EXPECT_EQ(parse_error("InputFile a\nNumThings 1\nRatio 0\n", reg), "");
}

TEST(ParameterFile, BadBoolAndBadEnumAreRejected) {
  const auto reg = small_registry();
  std::string e = parse_error("InputFile a\nSwitch yes\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Switch: 'yes' is not a switch")) << e;
  e = parse_error("InputFile a\nMode medium\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Mode: 'medium' is not one of: fast, slow")) << e;
}

TEST(ParameterFile, MissingRequiredKeyIsReported) {
  const std::string e = parse_error("Ratio 0.2\n", small_registry());
  EXPECT_TRUE(contains(e, "run.param: InputFile: required parameter missing")) << e;
}

TEST(ParameterFile, KeyWithoutValueOrWithTwoValuesIsRejected) {
  const auto reg = small_registry();
  std::string e = parse_error("InputFile a\nRatio\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Ratio: no value given")) << e;
  e = parse_error("InputFile a\nRatio 0.1 0.2\n", reg);
  EXPECT_TRUE(contains(e, "run.param:2: Ratio: more than one value")) << e;
}

TEST(ParameterFile, AllProblemsOfOneFileAreReportedTogether) {
  const std::string e = parse_error(
      "InputFile a\n"
      "Unknown 1\n"
      "NumThings 99\n"
      "Switch 2\n",
      small_registry());
  EXPECT_TRUE(contains(e, "3 problems")) << e;
  EXPECT_TRUE(contains(e, "run.param:2: Unknown: unknown parameter")) << e;
  EXPECT_TRUE(contains(e, "run.param:3: NumThings: value 99 is outside")) << e;
  EXPECT_TRUE(contains(e, "run.param:4: Switch: '2' is not a switch")) << e;
}

TEST(ParameterFile, GettersRejectTheWrongTypeAndUnknownNames) {
  const auto reg = small_registry();
  const auto ps = ParameterSet::parse_text("InputFile a\n", "x", reg);
  EXPECT_THROW(ps.get_int("Ratio"), mpsph::Error);
  EXPECT_THROW(ps.get_double("NumThings"), mpsph::Error);
  EXPECT_THROW(ps.get_bool("Mode"), mpsph::Error);
  EXPECT_THROW(ps.get_double("NotThere"), mpsph::Error);
}

TEST(ParameterFile, SetValidatesLikeAFileValue) {
  const auto reg = small_registry();
  auto ps = ParameterSet::parse_text("InputFile a\n", "x", reg);
  ps.set("Ratio", "0.75");
  EXPECT_DOUBLE_EQ(ps.get_double("Ratio"), 0.75);
  EXPECT_THROW(ps.set("Ratio", "3"), mpsph::Error);
  EXPECT_THROW(ps.set("Mode", "other"), mpsph::Error);
  EXPECT_THROW(ps.set("Nope", "1"), mpsph::Error);
}

TEST(ParameterRegistry, RejectsDoubleDeclarationAndBadDefaults) {
  ParameterRegistry r;
  r.add(spec("A", ParamType::Int, std::string("1")));
  EXPECT_THROW(r.add(spec("A", ParamType::Int, std::string("1"))), mpsph::Error);
  EXPECT_THROW(r.add(spec("B", ParamType::Int, std::string("20"), 0, 10)), mpsph::Error);
}

TEST(ParameterFile, UsedValuesFileListsEveryKeyAndParsesBack) {
  const auto dir = fresh_dir();
  const auto reg = small_registry();
  const auto ps = ParameterSet::parse_text("InputFile in.h5\nRatio 0.125\n", "x", reg);
  const auto file = dir / "parameters-usedvalues";
  ps.write_used_values(file);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  in.close();
  std::istringstream ls(ss.str());
  std::string line;
  std::size_t lines = 0;
  while (std::getline(ls, line)) {
    std::istringstream w(line);
    std::string k, v;
    w >> k >> v;
    ASSERT_NE(reg.find(k), nullptr) << line;
    EXPECT_EQ(v, ps.values().at(k)) << line;
    ++lines;
  }
  EXPECT_EQ(lines, reg.specs().size());
  const auto again = ParameterSet::parse_file(file, reg);
  EXPECT_EQ(again.values(), ps.values());
  std::filesystem::remove_all(dir);
}

TEST(RealParameterTable, MinimalFileParsesAndDefaultsCoverEveryKey) {
  const auto& reg = mpsph::sim::parameter_registry();
  std::string text;
  for (const auto& s : reg.specs())
    if (!s.default_value) {
      if (s.type == ParamType::Double || s.type == ParamType::Int) text += s.name + " 1\n";
      else text += s.name + " value\n";
    }
  const auto ps = ParameterSet::parse_text(text, "minimal.param", reg);
  EXPECT_EQ(ps.values().size(), reg.specs().size());
  EXPECT_EQ(ps.get_string("InitCondFile"), "value");
  EXPECT_DOUBLE_EQ(ps.get_double("TimeMax"), 1.0);
  EXPECT_EQ(ps.get_string("SnapshotFileBase"), "snapshot");
  EXPECT_EQ(ps.get_int("NumFilesPerSnapshot"), 1);
}

TEST(RealParameterTable, EmptyFileReportsEveryRequiredKey) {
  const auto& reg = mpsph::sim::parameter_registry();
  const std::string e = parse_error("", reg);
  std::size_t required = 0;
  for (const auto& s : reg.specs())
    if (!s.default_value) {
      ++required;
      EXPECT_TRUE(contains(e, "run.param: " + s.name + ": required parameter missing")) << s.name;
    }
  EXPECT_GE(required, 3u);
  EXPECT_TRUE(contains(e, std::to_string(required) + " problem")) << e;
}

TEST(RealParameterTable, OutOfRangeAndUnknownKeysInARealFile) {
  const auto& reg = mpsph::sim::parameter_registry();
  const std::string e = parse_error(
      "InitCondFile ic.hdf5\nOutputDir out\nTimeMax 1\nNumFilesPerSnapshot 0\nTypeOfOpeningCriterion best\n"
      "ErrTolTheta2 0.5\n",
      reg);
  EXPECT_TRUE(contains(e, "run.param:4: NumFilesPerSnapshot: value 0 is outside")) << e;
  EXPECT_TRUE(contains(e, "run.param:5: TypeOfOpeningCriterion: 'best' is not one of")) << e;
  EXPECT_TRUE(contains(e, "run.param:6: ErrTolTheta2: unknown parameter")) << e;
}

}  // namespace

namespace {

// parameters-usedvalues is a valid parameter file: feeding it back gives the same run.
TEST(RealParameterTable, UsedValuesFileParsesBackToTheSameValues) {
  const auto dir = fresh_dir();
  const auto& reg = mpsph::sim::parameter_registry();
  const auto ps =
      ParameterSet::parse_text("InitCondFile ic.hdf5\nOutputDir out\nTimeMax 2.5\n", "x", reg);
  const auto file = dir / "parameters-usedvalues";
  ps.write_used_values(file);
  std::string err;
  try {
    const auto again = ParameterSet::parse_file(file, reg);
    EXPECT_EQ(again.values(), ps.values());
  } catch (const mpsph::Error& e) {
    err = e.what();
  }
  EXPECT_EQ(err, "");
  std::filesystem::remove_all(dir);
}

}  // namespace
