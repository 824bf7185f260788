#pragma once
// Wall-clock accounting per area of the step (timings.txt).

#include <chrono>
#include <string>
#include <vector>

namespace mpsph {

class Timers {
 public:
  // Index of an area, created on first use; call once at set-up, not per step.
  int area(const std::string& name);
  void add(int area, double seconds);
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& step() const { return step_; }
  const std::vector<double>& total() const { return total_; }
  void end_step();  // step -> total, step reset
  // Totals of an earlier process of the same run (a resume): same areas, same order.
  void restore_totals(const std::vector<double>& total);

 private:
  std::vector<std::string> names_;
  std::vector<double> step_, total_;
};

// Adds the lifetime of the scope to an area.
class ScopedTimer {
 public:
  ScopedTimer(Timers& t, int area) : t_(t), area_(area), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    t_.add(area_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  Timers& t_;
  int area_;
  std::chrono::steady_clock::time_point start_;
};

double wall_seconds();  // monotonic, since an arbitrary origin

}  // namespace mpsph
