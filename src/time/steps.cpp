#include "mpsph/time/steps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mpsph/core/error.hpp"

namespace mpsph::time {

double dt_gravity(double eta, double eps, double acc, double dt_max) {
  if (!(eta > 0.0) || !(eps > 0.0) || !(dt_max > 0.0))
    throw Error("dt_gravity: ErrTolIntAccuracy (" + std::to_string(eta) + "), softening (" + std::to_string(eps) +
                ") and MaxSizeTimestep (" + std::to_string(dt_max) + ") must be > 0");
  if (!std::isfinite(acc)) throw Error("dt_gravity: non-finite acceleration " + std::to_string(acc));
  if (acc <= 0.0) return dt_max;
  return std::min(dt_max, std::sqrt(2.0 * eta * eps / acc));
}

int synchronised_bin(int old_bin, int wanted_bin, Tick t_now) {
  if (wanted_bin < 0 || wanted_bin > kMaxBin)
    throw Error("timestep: bin " + std::to_string(wanted_bin) + " outside [0, " + std::to_string(kMaxBin) + "]");
  if (old_bin < 0) {
    int b = wanted_bin;
    while (b > 0 && t_now % bin_ticks(b) != 0) --b;
    return b;
  }
  if (wanted_bin <= old_bin) return wanted_bin;
  return t_now % bin_ticks(wanted_bin) == 0 ? wanted_bin : old_bin;
}

Tick next_sync(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin) {
  if (bin.empty() || bin.size() != t_begin.size())
    throw Error("next_sync: needs one bin and one step-begin tick per particle, and at least one particle");
  Tick t = std::numeric_limits<Tick>::max();
  for (std::size_t i = 0; i < bin.size(); ++i) t = std::min(t, t_begin[i] + bin_ticks(bin[i]));
  return t;
}

void active_set(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin, Tick t_now,
                std::vector<std::size_t>& out) {
  if (bin.size() != t_begin.size()) throw Error("active_set: bin and t_begin differ in length");
  out.clear();
  for (std::size_t i = 0; i < bin.size(); ++i)
    if (t_begin[i] + bin_ticks(bin[i]) == t_now) out.push_back(i);
}

std::string bin_summary(std::span<const std::uint8_t> bin, std::span<const Tick> t_begin, Tick t_now) {
  std::array<std::size_t, kMaxBin + 1> count{}, active{};
  for (std::size_t i = 0; i < bin.size(); ++i) {
    if (bin[i] > kMaxBin) continue;
    ++count[bin[i]];
    if (t_begin[i] + bin_ticks(bin[i]) == t_now) ++active[bin[i]];
  }
  std::string s = "bins";
  for (int b = kMaxBin; b >= 0; --b)
    if (count[b] > 0) s += " " + std::to_string(b) + ":" + std::to_string(count[b]) + (active[b] ? "*" : "");
  return s;
}

WakePlan plan_wake(const Segment& seg, Tick t_begin, int old_bin, int new_bin, Tick t_now) {
  const Tick old_step = bin_ticks(old_bin), step = bin_ticks(new_bin);
  if (!(new_bin >= 0 && new_bin < old_bin && t_begin < t_now && t_now < t_begin + old_step))
    throw Error("plan_wake: no running step to shorten (t_begin " + std::to_string(t_begin) + ", bin " +
                std::to_string(old_bin) + " -> " + std::to_string(new_bin) + ", now " + std::to_string(t_now) + ")");
  WakePlan p;
  // Last grid point strictly before now: the restarted step ends at or after now.
  p.new_begin = t_begin + ((t_now - t_begin - 1) / step) * step;
  p.ends_now = p.new_begin + step == t_now;
  const double h_old = 0.5 * seg.interval(0, old_step);  // the opening half-kick to undo
  const double half = 0.5 * seg.interval(0, step);       // the new opening half-kick
  const double sub = seg.interval(t_begin, p.new_begin);  // sub-steps taken with the stored acceleration
  const double rest = seg.interval(p.new_begin, t_now);   // drift since the restarted step began
  p.kick = sub + half - h_old;
  // x(t_now) of the sub-stepped particle minus that of the drifted one (KDK is
  // exact for a constant acceleration): a (sub^2/2 - h_old sub + kick rest).
  p.drift = 0.5 * sub * sub - h_old * sub + p.kick * rest;
  p.since_mid = rest - half;
  return p;
}

}  // namespace mpsph::time
