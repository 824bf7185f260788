#pragma once
// When snapshots are due, and the log files of a run (info.txt, energy.txt,
// timings.txt) in the output folder.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mpsph/core/params.hpp"

namespace mpsph::sim {

// The most output times a run may have (snapshots, and statistics lines
// separately): each is a segment end at which every particle is
// synchronised, so more would be a mistake (TimeBetStatistics 1e-7) that
// runs for days. Checked before any list is built (docs/parameters.md).
inline constexpr std::size_t kMaxOutputTimes = 10000;

// "%g" of a time, for messages.
std::string fmt_time(double t);

// Output times from OutputListFilename or from TimeOfFirstSnapshot +
// k TimeBetSnapshot; the end time is always an output.
class OutputSchedule {
 public:
  OutputSchedule() = default;
  static OutputSchedule from_params(const ParameterSet& p);
  const std::vector<double>& times() const { return times_; }
  // Index of the next output not yet written.
  std::size_t next() const { return next_; }
  bool done() const { return next_ >= times_.size(); }
  double next_time() const { return times_[next_]; }
  void advance() { ++next_; }
  void skip_before(double t);  // outputs earlier than the start time are not written

 private:
  std::vector<double> times_;
  std::size_t next_ = 0;
};

// TimeBegin + k TimeBetStatistics before TimeMax (empty if the interval is 0).
std::vector<double> statistics_times(const ParameterSet& p);

// A text log with a header line, written by rank 0 only, flushed every line
// so that nothing is lost when a run is killed.
class LogFile {
 public:
  LogFile() = default;
  LogFile(const std::filesystem::path& path, const std::string& header, bool enabled);
  // A resumed run's log: cut back to `bytes` (what was written when the
  // checkpoint was taken, so lines of the interrupted run after it go) and
  // appended to from there.
  static LogFile resume(const std::filesystem::path& path, std::uint64_t bytes, bool enabled);
  void line(const std::string& text);
  // Bytes in the file so far (0 on ranks that do not write).
  std::uint64_t bytes() const;
  explicit operator bool() const { return f_ != nullptr; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> f_;
};

}  // namespace mpsph::sim
