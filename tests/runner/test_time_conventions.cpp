// Time conventions as documented (issue 9, item 16): the toy preset's GUEs start at
// t_1 = 1, t_2 = 2, t_3 = 3 (the paper's), i.e. GUE g is first on the road, and first
// makes a packet, at step t_g; nobody is there at t = 0 (docs/model.md, "Time steps").

#include <gtest/gtest.h>

#include "uabs/env/toy.hpp"
#include "uabs/env/uabs_env.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

using namespace uabs;

TEST(TimeConventions, ToyPresetGuesAppearAtTheirStartStepsOneTwoThree) {
  const auto config = runner::loadExperimentConfig("toy", {});
  ASSERT_EQ(config.scenario.toy.start_steps, (std::vector<int>{1, 2, 3}));
  for (const bool clockwise : {true, false}) {
    traffic::ScriptedTraffic traffic(env::toyVehicles(config.scenario.toy, config.task.area, clockwise),
                                     config.task.step_s);
    env::UabsEnv environment(config.task, traffic);
    environment.reset(1, 0);
    EXPECT_TRUE(environment.traffic().vehicles().empty()) << "t = 0";
    for (int t = 1; t <= 4; ++t) {
      environment.step(0);
      const auto& v = environment.traffic().vehicles();
      ASSERT_EQ(v.size(), static_cast<std::size_t>(std::min(t, 3))) << "t = " << t;
      // The newest GUE enters at the bottom-right corner, where the UABS starts.
      if (t <= 3) {
        EXPECT_EQ(environment.traffic().name(v.back().id), "gue" + std::to_string(t));
        EXPECT_NEAR(v.back().position.x(), 20.0, 1e-9);
        EXPECT_NEAR(v.back().position.y(), 0.0, 1e-9);
      }
      // p_msg = 1: every GUE on the road makes its packet at the step it is there.
      int made = 0;
      for (auto m : environment.packets().made) made += m;
      EXPECT_EQ(made, std::min(t, 3)) << "t = " << t;
    }
  }
}
