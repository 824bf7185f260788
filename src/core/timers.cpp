#include "mpsph/core/timers.hpp"

#include "mpsph/core/error.hpp"

namespace mpsph {

int Timers::area(const std::string& name) {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return int(i);
  names_.push_back(name);
  step_.push_back(0.0);
  total_.push_back(0.0);
  return int(names_.size() - 1);
}

void Timers::charge_running(Clock::time_point now) {
  if (running_ >= 0) step_[running_] += std::chrono::duration<double>(now - since_).count();
  since_ = now;
}

void Timers::end_step() {
  for (std::size_t i = 0; i < step_.size(); ++i) {
    total_[i] += step_[i];
    step_[i] = 0.0;
  }
}

void Timers::restore_totals(const std::vector<double>& total) {
  if (total.size() != total_.size())
    throw Error("timer totals of " + std::to_string(total.size()) + " areas, this run has " +
                std::to_string(total_.size()));
  total_ = total;
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace mpsph
