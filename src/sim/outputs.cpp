#include "mpsph/sim/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mpsph/core/error.hpp"

namespace mpsph::sim {

OutputSchedule OutputSchedule::from_params(const ParameterSet& p) {
  OutputSchedule s;
  const double t0 = p.get_double("TimeBegin"), t1 = p.get_double("TimeMax");
  if (p.get_bool("OutputListOn")) {
    const std::string& file = p.get_string("OutputListFilename");
    std::ifstream in(file);
    if (!in) throw Error(p.source() + ": OutputListFilename: cannot open '" + file + "'");
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (auto c = line.find_first_of("%#"); c != std::string::npos) line.erase(c);
      std::istringstream ls(line);
      double t;
      if (!(ls >> t)) {
        std::string rest;
        if (ls.clear(), ls >> rest) throw Error(file + ":" + std::to_string(lineno) + ": not a time: '" + rest + "'");
        continue;
      }
      if (t > t1 * (1 + 1e-12) || t < t0 * (1 - 1e-12))
        throw Error(file + ":" + std::to_string(lineno) + ": output time " + std::to_string(t) + " lies outside [TimeBegin, TimeMax]");
      s.times_.push_back(t);
    }
  } else {
    const double first = std::max(p.get_double("TimeOfFirstSnapshot"), t0);
    const double dt = p.get_double("TimeBetSnapshot");
    if (dt > 0) {
      const long n = long(std::floor((t1 - first) / dt * (1 + 1e-12)));
      if (n > 100000) throw Error(p.source() + ": TimeBetSnapshot: " + std::to_string(n) + " snapshots requested; that is surely a mistake");
      for (long k = 0; k <= n; ++k) s.times_.push_back(first + k * dt);
    } else if (first <= t1 * (1 + 1e-12)) {  // a first snapshot after TimeMax is not written
      s.times_.push_back(first);
    }
  }
  s.times_.push_back(t1);
  std::sort(s.times_.begin(), s.times_.end());
  // Merge times that coincide to round-off (e.g. the last interval output and TimeMax).
  std::vector<double> merged;
  for (double t : s.times_)
    if (merged.empty() || t - merged.back() > 1e-9 * std::max(1.0, std::abs(t))) merged.push_back(t);
  s.times_ = merged;
  return s;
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
