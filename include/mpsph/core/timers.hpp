#pragma once
// Wall-clock accounting per area of the step (timings.txt).

#include <chrono>
#include <string>
#include <vector>

namespace mpsph {

class ScopedTimer;

class Timers {
 public:
  // Index of an area, created on first use; call once at set-up, not per step.
  int area(const std::string& name);
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& step() const { return step_; }
  const std::vector<double>& total() const { return total_; }
  void end_step();  // step -> total, step reset
  // Totals of an earlier process of the same run (a resume): same areas, same order.
  void restore_totals(const std::vector<double>& total);

 private:
  friend class ScopedTimer;
  using Clock = std::chrono::steady_clock;
  void charge_running(Clock::time_point now);  // the running area's time up to now
  std::vector<std::string> names_;
  std::vector<double> step_, total_;
  int running_ = -1;        // the innermost open ScopedTimer's area
  Clock::time_point since_;  // when it last started counting
};

// Adds the lifetime of the scope to an area. Scopes nest exclusively: an
// inner scope's time is its own area's, not also the enclosing one's, so the
// areas add up to at most the wall time (the MPI exchanges inside the
// feedback were counted twice before).
class ScopedTimer {
 public:
  ScopedTimer(Timers& t, int area) : t_(t), outer_(t.running_) {
    t_.charge_running(Timers::Clock::now());
    t_.running_ = area;
  }
  ~ScopedTimer() {
    t_.charge_running(Timers::Clock::now());
    t_.running_ = outer_;
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  Timers& t_;
  int outer_;
};

double wall_seconds();  // monotonic, since an arbitrary origin

}  // namespace mpsph
