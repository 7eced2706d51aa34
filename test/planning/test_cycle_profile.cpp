#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/cycle_profile.hpp"

// Heap allocations of this binary are counted (support/allocation_counter.hpp): adding a cycle
// to a profile must make none.

namespace edwa {
namespace {

TEST(CycleProfile, QuantilesOfAKnownSampleWithinTheBinResolution) {
  CycleProfile profile;
  profile.configure({"uniform", "constant", "never"});
  StageTimes t;
  t.count = 3;
  const std::size_t before = g_allocations;
  for (int i = 1; i <= 1000; ++i) {  // 1 µs .. 1 ms
    t.clear();
    t.ms[0] = 0.001f * static_cast<float>(i);
    t.ms[1] = 2.5f;
    profile.add(t);  // stage 2 never ran (negative)
  }
  EXPECT_EQ(g_allocations - before, 0u);
  const std::vector<CycleProfile::Stage> s = profile.summary();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].cycles, 1000u);
  EXPECT_NEAR(s[0].median_ms, 0.5005, 0.03 * 0.5005);
  EXPECT_NEAR(s[0].p99_ms, 0.990, 0.03 * 0.990);
  EXPECT_NEAR(s[0].mean_ms, 0.5005, 1e-4);
  EXPECT_FLOAT_EQ(s[0].max_ms, 1.0f);
  EXPECT_NEAR(s[1].median_ms, 2.5, 0.03 * 2.5);
  EXPECT_LE(s[1].p99_ms, 2.5 + 1e-6);  // never above the largest sample
  EXPECT_EQ(s[2].cycles, 0u);
  char line[256];
  profile.format(line, sizeof line);
  EXPECT_NE(std::string(line).find("uniform 0.5"), std::string::npos) << line;
  EXPECT_EQ(std::string(line).find("never"), std::string::npos) << line;  // stages that never ran are left out
}

TEST(CycleProfile, TooManyStagesIsAnErrorNamingTheCount) {
  CycleProfile profile;
  std::vector<std::string> names(StageTimes::kMaxStages + 1, "s");
  try {
    profile.configure(names);
    FAIL() << "accepted " << names.size() << " stages";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(names.size())), std::string::npos) << e.what();
  }
}

TEST(HostCycleTimer, TheCycleHoldsItsStagesAndTheHostsStagesSurroundThePlanners) {
  HostCycleTimer timer;
  timer.configure("cycle", {"before"}, {"planner a", "planner b"}, {"after"});
  StageTimes planner;
  planner.count = 2;
  planner.clear();
  planner.ms[0] = 0.25f;  // planner b did not run
  const std::size_t before = g_allocations;
  for (int i = 0; i < 100; ++i) {
    timer.begin();
    timer.markBefore(0);
    timer.plannerDone(planner);
    timer.markAfter(0);
    timer.end();
  }
  EXPECT_EQ(g_allocations - before, 0u);
  const std::vector<CycleProfile::Stage> s = timer.profile().summary();
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].name, "cycle");
  EXPECT_EQ(s[2].name, "planner a");
  EXPECT_EQ(s[0].cycles, 100u);
  EXPECT_EQ(s[1].cycles, 100u);
  EXPECT_EQ(s[3].cycles, 0u);
  EXPECT_EQ(s[4].cycles, 100u);
  EXPECT_NEAR(s[2].median_ms, 0.25, 0.03 * 0.25);
  // The host's own stages are what they took, not the planner's figures.
  EXPECT_LT(s[1].median_ms, 0.25);
}

}  // namespace
}  // namespace edwa
