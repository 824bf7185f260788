// Wall-clock areas: nested scopes are exclusive, totals survive a resume.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "mpsph/core/error.hpp"
#include "mpsph/core/timers.hpp"

namespace {

using namespace std::chrono_literals;

TEST(Timers, InnerScopeTimeIsNotAlsoTheOuterAreas) {
  mpsph::Timers t;
  const int outer = t.area("feedback"), inner = t.area("communication");
  const double w0 = mpsph::wall_seconds();
  {
    mpsph::ScopedTimer a(t, outer);
    mpsph::ScopedTimer b(t, inner);
    std::this_thread::sleep_for(40ms);
  }
  const double wall = mpsph::wall_seconds() - w0;
  EXPECT_GE(t.step()[inner], 0.040);
  // The outer scope ran only the few instructions around the inner one.
  EXPECT_LT(t.step()[outer], 0.5 * t.step()[inner]);
  EXPECT_LE(t.step()[outer] + t.step()[inner], wall);
}

TEST(Timers, OuterCountsAgainAfterTheInnerCloses) {
  mpsph::Timers t;
  const int outer = t.area("outer"), inner = t.area("inner");
  {
    mpsph::ScopedTimer a(t, outer);
    { mpsph::ScopedTimer b(t, inner); }
    std::this_thread::sleep_for(30ms);
  }
  EXPECT_GE(t.step()[outer], 0.030);
  EXPECT_LT(t.step()[inner], 0.5 * t.step()[outer]);
  t.end_step();
  EXPECT_EQ(t.step()[outer], 0.0);
  EXPECT_GE(t.total()[outer], 0.030);
}

TEST(Timers, RestoredTotalsMustHaveTheSameAreas) {
  mpsph::Timers t;
  t.area("a");
  t.area("b");
  t.restore_totals({1.5, 2.5});
  EXPECT_EQ(t.total()[1], 2.5);
  EXPECT_THROW(t.restore_totals({1.0}), mpsph::Error);
}

}  // namespace
