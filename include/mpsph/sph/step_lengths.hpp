#pragma once
// Each gas particle's current step length, as the viscosity limiter of the
// force loop and the Saitoh–Makino limiter read it for a neighbour j.
//
// In a run the step is a function of the particle's time bin, so it is read
// through a table of the bins' lengths: nothing is filled per particle each
// step and a loop over the active particles stays O(active) (issue 19 item 3).
// Tests and benchmarks may instead give one length per particle.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace mpsph::sph {

class StepLengths {
 public:
  // The length of every possible bin value; values beyond the timeline's
  // bins stay 0 (no step).
  using BinTable = std::array<double, 256>;

  StepLengths() = default;  // none: the limiters are off
  StepLengths(std::span<const std::uint8_t> bins, const BinTable& length_of_bin)
      : n_(bins.size()), bin_(bins.data()), of_bin_(&length_of_bin) {}
  StepLengths(std::span<const double> per_particle) : n_(per_particle.size()), each_(per_particle.data()) {}
  StepLengths(const std::vector<double>& per_particle) : StepLengths(std::span<const double>(per_particle)) {}

  bool empty() const { return n_ == 0; }
  std::size_t size() const { return n_; }
  double operator[](std::size_t i) const { return each_ ? each_[i] : (*of_bin_)[bin_[i]]; }

 private:
  std::size_t n_ = 0;
  const double* each_ = nullptr;
  const std::uint8_t* bin_ = nullptr;
  const BinTable* of_bin_ = nullptr;
};

}  // namespace mpsph::sph
