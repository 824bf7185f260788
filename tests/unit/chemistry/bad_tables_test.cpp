// Broken copies of the yield tables, written into a temporary folder: every
// problem is reported as mpsph::Error naming the file (and file:line for a
// bad row) and what is wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "chemistry_test_support.hpp"
#include "mpsph/core/error.hpp"

namespace mpsph::chemistry {
namespace {

class BadTables : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mpsph_chemistry_bad_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    for (auto name : {Yields::kSniiFile, Yields::kSniaFile, Yields::kSolarFile}) {
      std::filesystem::copy_file(testing::yields_dir() / name, dir_ / name);
      std::filesystem::permissions(dir_ / name, std::filesystem::perms::owner_write,
                                   std::filesystem::perm_options::add);
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::string> lines(std::string_view name) const {
    std::ifstream in(dir_ / name);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }

  // 1-based number of the first line whose whitespace fields start with `prefix`.
  int find_line(std::string_view name, const std::vector<std::string>& prefix) const {
    const auto ls = lines(name);
    for (std::size_t i = 0; i < ls.size(); ++i) {
      std::istringstream s(ls[i]);
      bool match = true;
      for (const auto& p : prefix) {
        std::string f;
        if (!(s >> f) || f != p) {
          match = false;
          break;
        }
      }
      if (match) return static_cast<int>(i + 1);
    }
    ADD_FAILURE() << "no line starting with " << prefix.front() << " in " << name;
    return 0;
  }

  // Rewrites line n (1-based) of `name` with fields[col] = value (an empty
  // value drops the field), or deletes the line if col < 0.
  void edit(std::string_view name, int n, int col, const std::string& value = "") {
    auto ls = lines(name);
    auto& l = ls.at(static_cast<std::size_t>(n - 1));
    if (col < 0) {
      ls.erase(ls.begin() + (n - 1));
    } else {
      std::istringstream s(l);
      std::vector<std::string> f;
      for (std::string x; s >> x;) f.push_back(x);
      if (value.empty()) {
        f.erase(f.begin() + col);
      } else {
        f.at(static_cast<std::size_t>(col)) = value;
      }
      l.clear();
      for (const auto& x : f) l += "  " + x;
    }
    std::ofstream out(dir_ / name, std::ios::trunc);
    for (const auto& x : ls) out << x << '\n';
  }

  std::string load_error() const {
    try {
      (void)Yields::load(dir_);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }

  std::string at(std::string_view name, int n) const {
    return (dir_ / name).string() + ":" + std::to_string(n) + ":";
  }

  std::filesystem::path dir_;
};

// Expects the message to contain every piece.
void expect_contains(const std::string& msg, const std::vector<std::string>& pieces) {
  for (const auto& p : pieces) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

TEST_F(BadTables, TheUntouchedCopiesLoad) { EXPECT_EQ(load_error(), "no error"); }

TEST_F(BadTables, MissingFilesAreNamed) {
  for (auto name : {Yields::kSniiFile, Yields::kSniaFile, Yields::kSolarFile}) {
    const auto keep = dir_ / (std::string(name) + ".keep");
    std::filesystem::rename(dir_ / name, keep);
    expect_contains(load_error(), {(dir_ / name).string(), "cannot open"});
    std::filesystem::rename(keep, dir_ / name);
  }
}

TEST_F(BadTables, LetterInASniiNumberColumnNamesFileLineAndColumn) {
  const int n = find_line(Yields::kSniiFile, {"1.9000E-03", "1e-1", "15"});
  edit(Yields::kSniiFile, n, 10, "5.O3954E+00");  // O column, letter O for zero
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "column 11 (O)", "not a finite number"});
}

TEST_F(BadTables, MissingSniiColumnNamesFileLine) {
  const int n = find_line(Yields::kSniiFile, {"0.0000E+00", "0", "25"});
  edit(Yields::kSniiFile, n, 7);  // drop He
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "expected 21 columns, found 20"});
}

TEST_F(BadTables, NegativeSniiMassNamesFileLine) {
  const int n = find_line(Yields::kSniiFile, {"1.9000E-02", "1", "40"});
  edit(Yields::kSniiFile, n, 4, "-5.4620E+00");  // M_rem
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "column 5 (M_rem)", "negative"});
}

TEST_F(BadTables, SniiElementsMustAddUpToTheEjectedMass) {
  const int n = find_line(Yields::kSniiFile, {"1.9000E-04", "1e-2", "20"});
  edit(Yields::kSniiFile, n, 10, "2.61508E+00");  // O 1.61508 -> 2.61508: more than M_ej allows
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "more than M_ej"});
  SetUp();
  edit(Yields::kSniiFile, n, 6, "9.07610E+00");  // H + 0.001: breaks H + He + Metals = M_ej
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "H + He + Metals"});
}

TEST_F(BadTables, UnknownSniiMetallicityOrMassNamesFileLine) {
  const int n = find_line(Yields::kSniiFile, {"1.9000E-03", "1e-1", "22"});
  edit(Yields::kSniiFile, n, 0, "2.0000E-03");
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "not on the WW95 metallicity grid"});
  SetUp();
  edit(Yields::kSniiFile, n, 2, "21");
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "not on the WW95 mass grid"});
  SetUp();
  edit(Yields::kSniiFile, n, 1, "1e-2");  // Z/Zsun disagrees with Z_init
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "Z/Zsun"});
}

TEST_F(BadTables, DuplicateOrMissingSniiRowsAreReported) {
  const int n = find_line(Yields::kSniiFile, {"1.9000E-06", "1e-4", "13"});
  edit(Yields::kSniiFile, n, 2, "12");  // now a second 12 Msun row, and no 13
  expect_contains(load_error(), {at(Yields::kSniiFile, n), "second row", "first on line " + std::to_string(n - 1)});
  SetUp();
  edit(Yields::kSniiFile, n, -1);
  expect_contains(load_error(), {(dir_ / Yields::kSniiFile).string(), "no row for Z_init = 1.9e-06, M_nom = 13"});
}

TEST_F(BadTables, SniiHeaderProblemsNameFileLine) {
  const int h = find_line(Yields::kSniiFile, {"#", "Z_init", "Z/Zsun"});
  edit(Yields::kSniiFile, h, 8, "Carbon");  // the He column
  expect_contains(load_error(), {at(Yields::kSniiFile, h), "column header"});
}

TEST_F(BadTables, SniaProblemsNameFileLine) {
  const int fe = find_line(Yields::kSniaFile, {"Fe", "26"});
  edit(Yields::kSniaFile, fe, 2, "7.49O3e-1");
  expect_contains(load_error(), {at(Yields::kSniaFile, fe), "column 3 (M_ej)", "not a finite number"});
  SetUp();
  edit(Yields::kSniaFile, fe, 1);  // drop Z
  expect_contains(load_error(), {at(Yields::kSniaFile, fe), "expected 3 columns"});
  SetUp();
  edit(Yields::kSniaFile, fe, 2, "7.4904e-1");  // rows no longer add up to the header's total
  const int total = find_line(Yields::kSniaFile, {"#", "H", "and", "He"});
  expect_contains(load_error(), {at(Yields::kSniaFile, total), "stated total"});
  SetUp();
  edit(Yields::kSniaFile, fe, 1, "27");
  expect_contains(load_error(), {at(Yields::kSniaFile, fe), "Fe has Z = 26"});
  SetUp();
  edit(Yields::kSniaFile, fe, -1);
  expect_contains(load_error(), {(dir_ / Yields::kSniaFile).string(), "no row for element Fe"});
}

TEST_F(BadTables, SolarProblemsNameFileLine) {
  const int o = find_line(Yields::kSolarFile, {"8", "O"});
  edit(Yields::kSolarFile, o, 5, "9.54x011e-03");
  expect_contains(load_error(), {at(Yields::kSolarFile, o), "column 6 (X_i)", "not a finite number"});
  SetUp();
  edit(Yields::kSolarFile, o, 4);
  expect_contains(load_error(), {at(Yields::kSolarFile, o), "expected 7 columns"});
  SetUp();
  edit(Yields::kSolarFile, o, 5, "1.9545011e-02");  // fractions no longer add up to 1
  expect_contains(load_error(), {(dir_ / Yields::kSolarFile).string(), "add up to"});
}

}  // namespace
}  // namespace mpsph::chemistry
