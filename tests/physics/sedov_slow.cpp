// What the bounds of the Sedov run through the Simulation (sedov_quick.cpp,
// sedov_scene.hpp; derivation in docs/validation.md) separate: changes of
// the time stepping and of the neighbour tolerance must stay inside them,
// the missing limiter and half or twice the viscosity must not.
#include <gtest/gtest.h>

#include "sedov_scene.hpp"

using namespace mpsph::sedov_scene;

TEST(SedovBlast, SimulationBoundsSeparateTolerancesFromWrongPhysics) {
  int k = 0;
  for (const char* keys : {"CourantFac 0.075", "MaxNumNgbDeviation 0.01", "TimeBetStatistics 0.005",
                           "MaxSizeTimestep 0.001"})
    EXPECT_TRUE(within_bounds(run_sim_sedov("sedov_var" + std::to_string(k++), keys))) << keys;
  for (const char* keys : {"TimestepLimiter 0", "ArtBulkViscConst 0.4", "ArtBulkViscConst 1.6"})
    EXPECT_FALSE(within_bounds(run_sim_sedov("sedov_var" + std::to_string(k++), keys))) << keys;
}
