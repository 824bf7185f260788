#include "mpsph/sim/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mpsph/core/error.hpp"

namespace mpsph::sim {

namespace {

// Times closer than this are one output (setup.cpp merges them).
double time_resolution(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

// t0 + k dt for k = 1, 2, ... up to `last` (inclusive to round-off), at most
// kMaxOutputTimes of them: the count is checked before anything is stored,
// and an interval below the resolution of the times is an error, not an
// endless loop (TimeBegin 1 + 1e-17 is 1).
std::vector<double> interval_times(double first, double dt, double last, bool include_first,
                                   const std::string& key, const ParameterSet& p) {
  if (!(dt > time_resolution(last)))
    throw Error(p.where(key) + ": " + fmt_time(dt) + " is below the resolution of output times near t = " +
                fmt_time(last) + " (" + fmt_time(time_resolution(last)) + ")");
  const double n = std::floor((last - first) / dt * (1 + 1e-12)) + (include_first ? 1 : 0);
  if (n > double(kMaxOutputTimes))
    throw Error(p.where(key) + ": " + fmt_time(dt) + " gives " + fmt_time(n) + " output times between " +
                fmt_time(first) + " and " + fmt_time(last) + "; at most " + std::to_string(kMaxOutputTimes) +
                " are allowed");
  std::vector<double> out;
  for (long k = include_first ? 0 : 1; double(out.size()) < n; ++k) out.push_back(first + double(k) * dt);
  return out;
}

// One time per line; `%` and `#` start comments; anything else is an error.
std::vector<double> list_times(const std::string& file, double t0, double t1, const ParameterSet& p) {
  std::ifstream in(file);
  if (!in) throw Error(p.where("OutputListFilename") + ": cannot open '" + file + "'");
  std::vector<double> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto c = line.find_first_of("%#"); c != std::string::npos) line.erase(c);
    std::istringstream ls(line);
    std::string token, extra;
    if (!(ls >> token)) continue;
    const std::string where = file + ":" + std::to_string(lineno) + ": ";
    double t;
    if (!parse_decimal(token, t)) throw Error(where + "not a time: '" + token + "'");
    if (ls >> extra) throw Error(where + "one time per line ('" + extra + "' after '" + token + "')");
    if (t > t1 * (1 + 1e-12) || t < t0 * (1 - 1e-12))
      throw Error(where + "output time " + fmt_time(t) + " lies outside [TimeBegin, TimeMax] = [" + fmt_time(t0) +
                  ", " + fmt_time(t1) + "]");
    if (out.size() >= kMaxOutputTimes)
      throw Error(where + "more than " + std::to_string(kMaxOutputTimes) + " output times");
    out.push_back(t);
  }
  return out;
}

}  // namespace

std::string fmt_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

OutputSchedule OutputSchedule::from_params(const ParameterSet& p) {
  OutputSchedule s;
  const double t0 = p.get_double("TimeBegin"), t1 = p.get_double("TimeMax");
  if (p.get_bool("OutputListOn")) {
    s.times_ = list_times(p.get_string("OutputListFilename"), t0, t1, p);
  } else {
    const double first = std::max(p.get_double("TimeOfFirstSnapshot"), t0);
    const double dt = p.get_double("TimeBetSnapshot");
    if (dt > 0 && first <= t1 * (1 + 1e-12)) {
      s.times_ = interval_times(first, dt, t1, true, "TimeBetSnapshot", p);
    } else if (first <= t1 * (1 + 1e-12)) {  // a first snapshot after TimeMax is not written
      s.times_.push_back(first);
    }
  }
  s.times_.push_back(t1);
  std::sort(s.times_.begin(), s.times_.end());
  // Merge times that coincide to round-off (e.g. the last interval output and TimeMax).
  std::vector<double> merged;
  for (double t : s.times_)
    if (merged.empty() || t - merged.back() > time_resolution(t)) merged.push_back(t);
  s.times_ = merged;
  return s;
}

std::vector<double> statistics_times(const ParameterSet& p) {
  const double t0 = p.get_double("TimeBegin"), t1 = p.get_double("TimeMax");
  const double ds = p.get_double("TimeBetStatistics");
  if (!(ds > 0)) return {};
  std::vector<double> t = interval_times(t0, ds, t1, false, "TimeBetStatistics", p);
  while (!t.empty() && t.back() >= t1) t.pop_back();  // TimeMax is a segment end anyway
  return t;
}

void OutputSchedule::skip_before(double t) {
  while (!done() && next_time() < t - 1e-12 * std::max(1.0, std::abs(t))) ++next_;
}

LogFile::LogFile(const std::filesystem::path& path, const std::string& header, bool enabled) {
  if (!enabled) return;
  f_.reset(std::fopen(path.string().c_str(), "w"));
  if (!f_) throw Error(path.string() + ": cannot create log file");
  std::fputs(header.c_str(), f_.get());
  std::fputc('\n', f_.get());
  std::fflush(f_.get());
}

LogFile LogFile::resume(const std::filesystem::path& path, std::uint64_t bytes, bool enabled) {
  LogFile log;
  if (!enabled) return log;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size < bytes)
    throw Error(path.string() + ": the log is shorter than when the checkpoint was written (" +
                (ec ? ec.message() : std::to_string(size) + " < " + std::to_string(bytes) + " bytes") + ")");
  std::filesystem::resize_file(path, bytes);
  log.f_.reset(std::fopen(path.string().c_str(), "a"));
  if (!log.f_) throw Error(path.string() + ": cannot reopen log file");
  return log;
}

std::uint64_t LogFile::bytes() const {
  if (!f_) return 0;
  const long pos = std::ftell(f_.get());
  return pos < 0 ? 0 : std::uint64_t(pos);
}

void LogFile::line(const std::string& text) {
  if (!f_) return;
  std::fputs(text.c_str(), f_.get());
  std::fputc('\n', f_.get());
  std::fflush(f_.get());
}

}  // namespace mpsph::sim
