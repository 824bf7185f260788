// The wake-up arithmetic (physics.md §3.5): a particle woken in the middle
// of a long step ends with the velocity, entropy and position of a particle
// that took the short steps from the start of that step, with the same
// (stored) acceleration and entropy rate, to round-off.

#include <gtest/gtest.h>

#include <cmath>

#include "mpsph/core/error.hpp"
#include "mpsph/time/steps.hpp"

using namespace mpsph;
using namespace mpsph::time;

namespace {

struct State {
  double x, v, a_mid;
};

// KDK from the start of a step of `ticks`: opening half kick, then a drift
// of `drift_ticks` (what the run does between sync points).
State open_and_drift(const Segment& seg, State s, double acc, double dadt, Tick ticks, Tick drift_ticks) {
  const double h = 0.5 * seg.interval(0, ticks);
  s.v += acc * h;
  s.a_mid += dadt * h;
  s.x += s.v * seg.interval(0, drift_ticks);
  return s;
}

// The particle that took steps of 2^new_bin from t_begin until the last one
// that began before t_now, then drifted to t_now inside it.
State short_stepper(const Segment& seg, State s, double acc, double dadt, Tick t_begin, int new_bin, Tick t_now) {
  const Tick step = bin_ticks(new_bin);
  Tick t = t_begin;
  while (t + step < t_now) {
    s = open_and_drift(seg, s, acc, dadt, step, step);
    const double h = 0.5 * seg.interval(0, step);  // closing half kick
    s.v += acc * h;
    s.a_mid += dadt * h;
    t += step;
  }
  return open_and_drift(seg, s, acc, dadt, step, t_now - t);
}

TEST(WakeUp, WokenParticleEqualsOneThatTookTheShortStepsFromTheStart) {
  const Segment seg{0.3, 0.7};
  const State start{1.25, -3.0, 2.0e4};
  const double acc = 17.5, dadt = -850.0;
  int cases = 0, ends_now = 0;
  for (int old_bin : {6, 10, 14})
    for (int new_bin = 0; new_bin < old_bin; new_bin += 2)
      for (Tick since : {Tick(1), bin_ticks(old_bin) / 3, bin_ticks(old_bin) / 2, bin_ticks(old_bin) - 1}) {
        const Tick t_begin = 5 * bin_ticks(old_bin);
        const Tick t_now = t_begin + since;
        // The long step as it ran: opened at t_begin, drifted to t_now.
        State woken = open_and_drift(seg, start, acc, dadt, bin_ticks(old_bin), since);
        const WakePlan w = plan_wake(seg, t_begin, old_bin, new_bin, t_now);
        woken.v += acc * w.kick;
        woken.a_mid += dadt * w.kick;
        woken.x += acc * w.drift;
        const State ref = short_stepper(seg, start, acc, dadt, t_begin, new_bin, t_now);
        const double scale_x = std::abs(start.x) + std::abs(start.v) * seg.interval(0, bin_ticks(old_bin));
        EXPECT_NEAR(woken.v, ref.v, 1e-13 * (std::abs(ref.v) + 1)) << old_bin << " " << new_bin << " " << since;
        EXPECT_NEAR(woken.a_mid, ref.a_mid, 1e-13 * ref.a_mid) << old_bin << " " << new_bin << " " << since;
        EXPECT_NEAR(woken.x, ref.x, 1e-13 * scale_x) << old_bin << " " << new_bin << " " << since;
        // The restarted step starts on the finer grid, before now, and ends at or after now.
        EXPECT_EQ((w.new_begin - t_begin) % bin_ticks(new_bin), 0);
        EXPECT_LT(w.new_begin, t_now);
        EXPECT_GE(w.new_begin + bin_ticks(new_bin), t_now);
        EXPECT_EQ(w.ends_now, w.new_begin + bin_ticks(new_bin) == t_now);
        // predicted values at now refer to the restarted step's midpoint
        EXPECT_NEAR(w.since_mid, seg.interval(w.new_begin, t_now) - 0.5 * seg.interval(0, bin_ticks(new_bin)), 1e-15);
        ++cases;
        ends_now += w.ends_now;
      }
  // Both outcomes of physics.md §3.5 step 3 are covered.
  EXPECT_GT(ends_now, 0);
  EXPECT_LT(ends_now, cases);
}

TEST(WakeUp, NoRunningStepIsAnError) {
  const Segment seg{0.0, 1.0};
  EXPECT_THROW(plan_wake(seg, 0, 5, 6, 3), Error);   // not a shorter step
  EXPECT_THROW(plan_wake(seg, 0, 5, 2, 0), Error);   // the step has not begun
  EXPECT_THROW(plan_wake(seg, 0, 5, 2, 32), Error);  // the step is over
}

}  // namespace
