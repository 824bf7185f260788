#pragma once
// Run-time parameters: a registry in which every key is declared once (name,
// type, default or required, range, unit, help, owning module), and the
// parsed, validated set of effective values.
//
// Parameter files are GADGET-style `Key value` lines; `%` starts a comment.
// Unknown, missing, duplicated or malformed keys and out-of-range values are
// all collected and reported together as `file:line: Key: what is wrong`.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mpsph {

enum class ParamType { Int, Double, String, Bool, Enum, Path };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::optional<std::string> default_value;  // textual; none = required
  double min = -1e300, max = 1e300;          // inclusive, for Int/Double
  std::vector<std::string> choices;          // for Enum
  std::string unit;                          // "" = dimensionless / not a number
  std::string help;
  std::string module;
};

class ParameterRegistry {
 public:
  ParameterRegistry& add(ParamSpec spec);
  const ParamSpec* find(const std::string& name) const;
  const std::vector<ParamSpec>& specs() const { return specs_; }
  // Markdown reference (docs/parameters.md is this text, kept equal by a test).
  std::string markdown() const;

 private:
  std::vector<ParamSpec> specs_;
};

class ParameterSet {
 public:
  // Parses and validates; throws mpsph::Error listing every problem.
  static ParameterSet parse_file(const std::filesystem::path& file, const ParameterRegistry& reg);
  static ParameterSet parse_text(const std::string& text, const std::string& source_name,
                                 const ParameterRegistry& reg);

  double get_double(const std::string& name) const;
  long get_int(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;  // String, Enum, Path
  bool was_set(const std::string& name) const;                     // given in the file
  // "file:line: Name" where the key was given, "file: Name (default)" otherwise:
  // the start of an error message about a value that is valid alone but not
  // with the others.
  std::string where(const std::string& name) const;
  // Sets an effective value decided at start-up (e.g. a derived default);
  // validated like a file value.
  void set(const std::string& name, const std::string& value);

  // name -> effective textual value, for every registered key, defaults included.
  const std::map<std::string, std::string>& values() const { return text_; }
  const ParameterRegistry& registry() const { return *reg_; }
  const std::string& source() const { return source_; }
  // GADGET-4 style `parameters-usedvalues` file.
  void write_used_values(const std::filesystem::path& file) const;

 private:
  const ParamSpec& spec(const std::string& name, ParamType want) const;
  const ParameterRegistry* reg_ = nullptr;
  std::string source_;
  std::map<std::string, std::string> text_;
  std::map<std::string, bool> set_in_file_;
  std::map<std::string, int> line_;  // line of each key given in the file
};

// Builders for registry rows, so that each key is one readable line.
namespace param {


inline ParamSpec num(const char* name, ParamType t, std::optional<std::string> def, double lo, double hi, const char* unit,
              const char* help, const char* module) {
  ParamSpec s;
  s.name = name;
  s.type = t;
  s.default_value = std::move(def);
  s.min = lo;
  s.max = hi;
  s.unit = unit;
  s.help = help;
  s.module = module;
  return s;
}
inline ParamSpec dbl(const char* name, std::optional<std::string> def, double lo, double hi, const char* unit,
              const char* help, const char* module) {
  return num(name, ParamType::Double, std::move(def), lo, hi, unit, help, module);
}
inline ParamSpec integer(const char* name, std::optional<std::string> def, double lo, double hi, const char* help,
                  const char* module) {
  return num(name, ParamType::Int, std::move(def), lo, hi, "", help, module);
}
inline ParamSpec flag(const char* name, const char* def, const char* help, const char* module) {
  return num(name, ParamType::Bool, std::string(def), 0, 1, "", help, module);
}
inline ParamSpec text(const char* name, ParamType t, std::optional<std::string> def, const char* help,
               const char* module) {
  return num(name, t, std::move(def), -1e300, 1e300, "", help, module);
}
inline ParamSpec choice(const char* name, const char* def, std::vector<std::string> choices, const char* help,
                 const char* module) {
  ParamSpec s = text(name, ParamType::Enum, std::string(def), help, module);
  s.choices = std::move(choices);
  return s;
}

}  // namespace param

// Strict number syntax shared by parameter files, output lists and the
// command lines: plain decimal only (no hex, inf, nan, blanks or trailing
// characters), finite, no overflow. False if `s` is not such a number.
bool parse_decimal(const std::string& s, double& out);
bool parse_integer(const std::string& s, long& out);

// Validates one textual value against its spec; returns an error text or "".
std::string validate_param_value(const ParamSpec& spec, const std::string& value);

}  // namespace mpsph
