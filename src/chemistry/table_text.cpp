#include "table_text.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "mpsph/core/error.hpp"

namespace mpsph::chemistry::detail {

std::string where(const std::filesystem::path& file, int line) {
  return file.string() + ":" + std::to_string(line) + ": ";
}

std::ifstream open_table(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open the " + std::string(what) + " table");
  return in;
}

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t\r\n") == std::string::npos; }

bool is_comment(const std::string& line) {
  const auto p = line.find_first_not_of(" \t");
  return p != std::string::npos && line[p] == '#';
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

double number(const std::string& field, const std::filesystem::path& file, int line,
              std::string_view column) {
  double v = 0.0;
  const char* end = field.data() + field.size();
  const auto [p, ec] = std::from_chars(field.data(), end, v);
  if (ec != std::errc{} || p != end || !std::isfinite(v)) {
    throw Error(where(file, line) + "column " + std::string(column) + ": '" + field +
                "' is not a finite number");
  }
  return v;
}

double non_negative(const std::string& field, const std::filesystem::path& file, int line,
                    std::string_view column) {
  const double v = number(field, file, line, column);
  if (v < 0.0) {
    throw Error(where(file, line) + "column " + std::string(column) + ": " + field + " is negative");
  }
  return v;
}

double rounding(const std::string& field) {
  const auto e = field.find_first_of("eE");
  const std::string mantissa = field.substr(0, e);
  int exponent = 0;
  if (e != std::string::npos) exponent = std::stoi(field.substr(e + 1));
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

}  // namespace mpsph::chemistry::detail
