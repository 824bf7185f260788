#pragma once
// Reading the yield tables' plain text (internal to src/chemistry): lines
// split into whitespace-separated fields, fields turned into numbers, and
// every complaint prefixed with file:line.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace mpsph::chemistry::detail {

// "file:line: "
std::string where(const std::filesystem::path& file, int line);

// Opens file for reading or throws mpsph::Error naming it and what it holds.
std::ifstream open_table(const std::filesystem::path& file, std::string_view what);

bool is_blank(const std::string& line);
bool is_comment(const std::string& line);  // first non-blank character is '#'

std::vector<std::string> fields(const std::string& line);

// The whole field as a finite number, or mpsph::Error naming file:line and
// the column.
double number(const std::string& field, const std::filesystem::path& file, int line,
              std::string_view column);

// Same, and the value must be >= 0 (a mass, a fraction).
double non_negative(const std::string& field, const std::filesystem::path& file, int line,
                    std::string_view column);

// Half a unit in the last printed digit of a number field ("1.46967E+01" ->
// 5e-5): how far the printed value may be from the exact one.
double rounding(const std::string& field);

}  // namespace mpsph::chemistry::detail
