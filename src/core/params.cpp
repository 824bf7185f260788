#include "mpsph/core/params.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mpsph/core/error.hpp"

namespace mpsph {

namespace {

const char* type_name(ParamType t) {
  switch (t) {
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Bool: return "bool";
    case ParamType::Enum: return "enum";
    case ParamType::Path: return "path";
  }
  return "?";
}

// Only plain decimal notation: strtod would also take hex ("0x20" = 32),
// "inf", "nan" and leading blanks, none of which a parameter file means.
bool plain_decimal(const std::string& s, bool allow_fraction) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (!allow_fraction) return digits > 0 && i == s.size();
  if (i < s.size() && s[i] == '.')
    for (++i; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) ++digits;
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

}  // namespace

bool parse_decimal(const std::string& s, double& out) {
  if (!plain_decimal(s, true)) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  // (ERANGE also flags underflow to a denormal or zero: 1e-400 is not 0)
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(out);
}

bool parse_integer(const std::string& s, long& out) {
  if (!plain_decimal(s, false)) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

namespace {

std::string fmt_bound(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

std::string validate_param_value(const ParamSpec& spec, const std::string& v) {
  switch (spec.type) {
    case ParamType::Int: {
      long x;
      if (!parse_integer(v, x)) return "'" + v + "' is not an integer";
      if (x < spec.min || x > spec.max)
        return "value " + v + " is outside the allowed range [" + fmt_bound(spec.min) + ", " +
               fmt_bound(spec.max) + "]";
      return "";
    }
    case ParamType::Double: {
      double x;
      if (!parse_decimal(v, x)) return "'" + v + "' is not a number";
      if (x < spec.min || x > spec.max)
        return "value " + v + " is outside the allowed range [" + fmt_bound(spec.min) + ", " +
               fmt_bound(spec.max) + "]";
      return "";
    }
    case ParamType::Bool:
      if (v == "0" || v == "1") return "";
      return "'" + v + "' is not a switch (use 0 or 1)";
    case ParamType::Enum:
      for (const auto& c : spec.choices)
        if (c == v) return "";
      {
        std::string all;
        for (const auto& c : spec.choices) all += (all.empty() ? "" : ", ") + c;
        return "'" + v + "' is not one of: " + all;
      }
    case ParamType::String:
    case ParamType::Path:
      return "";
  }
  return "";
}

ParameterRegistry& ParameterRegistry::add(ParamSpec spec) {
  if (find(spec.name)) throw Error("parameter '" + spec.name + "' declared twice");
  if (spec.default_value) {
    const std::string err = validate_param_value(spec, *spec.default_value);
    if (!err.empty()) throw Error("parameter '" + spec.name + "': bad default: " + err);
  }
  specs_.push_back(std::move(spec));
  return *this;
}

const ParamSpec* ParameterRegistry::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::string ParameterRegistry::markdown() const {
  std::ostringstream o;
  o << "# Parameter reference\n\n"
       "Generated from the code's parameter table (`mpsph params --markdown`); a test keeps\n"
       "this file equal to it. Parameter files are `Key value` lines, `%` starts a comment.\n"
       "Keys without a default are required.\n";
  std::string module;
  for (const auto& s : specs_) {
    if (s.module != module) {
      module = s.module;
      o << "\n## " << module << "\n\n| key | type | default | range / choices | unit | meaning |\n"
        << "| --- | --- | --- | --- | --- | --- |\n";
    }
    std::string range;
    if (s.type == ParamType::Enum) {
      for (const auto& c : s.choices) range += (range.empty() ? "" : ", ") + c;
    } else if (s.type == ParamType::Int || s.type == ParamType::Double) {
      const bool lo = s.min > -1e299, hi = s.max < 1e299;
      if (lo && hi) range = "[" + fmt_bound(s.min) + ", " + fmt_bound(s.max) + "]";
      else if (lo) range = "≥ " + fmt_bound(s.min);
      else if (hi) range = "≤ " + fmt_bound(s.max);
    } else if (s.type == ParamType::Bool) {
      range = "0, 1";
    }
    o << "| `" << s.name << "` | " << type_name(s.type) << " | "
      << (s.default_value ? (s.default_value->empty() ? "(empty)" : "`" + *s.default_value + "`")
                          : "**required**")
      << " | " << range << " | " << s.unit << " | " << s.help << " |\n";
  }
  return o.str();
}

ParameterSet ParameterSet::parse_file(const std::filesystem::path& file, const ParameterRegistry& reg) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open parameter file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_text(ss.str(), file.string(), reg);
}

ParameterSet ParameterSet::parse_text(const std::string& text, const std::string& source,
                                      const ParameterRegistry& reg) {
  ParameterSet ps;
  ps.reg_ = &reg;
  ps.source_ = source;
  std::vector<std::string> problems;
  std::map<std::string, int> seen_line;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto c = line.find('%'); c != std::string::npos) line.erase(c);
    std::istringstream ls(line);
    std::string key, value, extra;
    if (!(ls >> key)) continue;
    const std::string where = source + ":" + std::to_string(lineno) + ": " + key + ": ";
    if (!(ls >> value)) {
      problems.push_back(where + "no value given");
      seen_line.emplace(key, lineno);
      continue;
    }
    if (ls >> extra) {
      problems.push_back(where + "more than one value ('" + extra + "' after '" + value + "')");
      seen_line.emplace(key, lineno);
      continue;
    }
    const ParamSpec* spec = reg.find(key);
    if (!spec) {
      problems.push_back(where + "unknown parameter");
      continue;
    }
    if (auto it = seen_line.find(key); it != seen_line.end()) {
      problems.push_back(where + "duplicated (first given on line " + std::to_string(it->second) + ")");
      continue;
    }
    seen_line[key] = lineno;
    if (std::string err = validate_param_value(*spec, value); !err.empty()) {
      problems.push_back(where + err);
      continue;
    }
    ps.text_[key] = value;
    ps.set_in_file_[key] = true;
    ps.line_[key] = lineno;
  }
  for (const auto& s : reg.specs()) {
    if (ps.text_.count(s.name)) continue;
    if (seen_line.count(s.name)) continue;  // given but malformed: already reported
    if (!s.default_value) {
      problems.push_back(source + ": " + s.name + ": required parameter missing (" + s.help + ")");
      continue;
    }
    ps.text_[s.name] = *s.default_value;
  }
  if (!problems.empty()) {
    std::string msg = std::to_string(problems.size()) + " problem" + (problems.size() > 1 ? "s" : "") +
                      " in parameter file " + source + ":";
    for (const auto& p : problems) msg += "\n  " + p;
    throw Error(msg);
  }
  return ps;
}

const ParamSpec& ParameterSet::spec(const std::string& name, ParamType want) const {
  const ParamSpec* s = reg_ ? reg_->find(name) : nullptr;
  if (!s) throw Error("internal: parameter '" + name + "' is not registered");
  const bool stringy = want == ParamType::String &&
                       (s->type == ParamType::String || s->type == ParamType::Enum || s->type == ParamType::Path);
  if (s->type != want && !stringy)
    throw Error("internal: parameter '" + name + "' read as " + type_name(want) + " but declared " +
                type_name(s->type));
  return *s;
}

double ParameterSet::get_double(const std::string& name) const {
  spec(name, ParamType::Double);
  return std::strtod(text_.at(name).c_str(), nullptr);
}

long ParameterSet::get_int(const std::string& name) const {
  spec(name, ParamType::Int);
  return std::strtol(text_.at(name).c_str(), nullptr, 10);
}

bool ParameterSet::get_bool(const std::string& name) const {
  spec(name, ParamType::Bool);
  return text_.at(name) == "1";
}

const std::string& ParameterSet::get_string(const std::string& name) const {
  spec(name, ParamType::String);
  return text_.at(name);
}

bool ParameterSet::was_set(const std::string& name) const { return set_in_file_.count(name) > 0; }

std::string ParameterSet::where(const std::string& name) const {
  if (auto it = line_.find(name); it != line_.end()) return source_ + ":" + std::to_string(it->second) + ": " + name;
  return source_ + ": " + name + " (default)";
}

void ParameterSet::set(const std::string& name, const std::string& value) {
  const ParamSpec* s = reg_->find(name);
  if (!s) throw Error("internal: parameter '" + name + "' is not registered");
  if (std::string err = validate_param_value(*s, value); !err.empty()) throw Error(name + ": " + err);
  text_[name] = value;
}

void ParameterSet::write_used_values(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw Error(file.string() + ": cannot write");
  // An empty value cannot be written as `Key value`; such keys appear as a
  // comment, and reading the file back gives them their (empty) default.
  for (const auto& s : reg_->specs()) {
    const std::string& v = text_.at(s.name);
    const std::string pad(s.name.size() < 36 ? 36 - s.name.size() : 1, ' ');
    if (v.empty()) out << "% " << s.name << pad << "(empty)\n";
    else out << s.name << pad << v << "\n";
  }
}

}  // namespace mpsph
