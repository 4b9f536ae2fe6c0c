// The live window's cut (src/live/window_cut.hpp): which rule wins when several hold, and
// that no rule fires before its time.

#include <gtest/gtest.h>

#include "window_cut.hpp"

namespace uabs::live {
namespace {

const CutRules kRules{60, 2.0, 5};

WindowStats users(int before, int n_before, int after, int n_after) {
  WindowStats s;
  for (int k = 0; k < n_before; ++k) s.step(0.001, before);
  for (int k = 0; k < n_after; ++k) s.step(0.001, after);
  return s;
}

/// After step `steps` of a window with 10 ground users throughout, nothing special.
CutState afterStep(int steps) {
  CutState s;
  s.stepped = true;
  s.steps = steps;
  s.expected_vehicles = 20;
  s.sim_time_s = 100.0 + steps;
  s.end_s = 1000.0;
  return s;
}

TEST(WindowCut, GoesOnWhenNothingHolds) {
  EXPECT_FALSE(windowCut(CutState{}, kRules, WindowStats{}));
  EXPECT_FALSE(windowCut(afterStep(10), kRules, users(10, 10, 10, 0)));
}

TEST(WindowCut, TStepsAreALengthCutAndAStopIsStopped) {
  CutState s = afterStep(300);
  s.done = true;
  s.stop = true;  // both: the window is whole
  const auto cut = windowCut(s, kRules, users(10, 300, 10, 0));
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->name, "length");
  EXPECT_FALSE(cut->ending);
  s.done = false;
  const auto stop = windowCut(s, kRules, users(10, 300, 10, 0));
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->name, "stopped");
  ASSERT_TRUE(stop->ending);
  EXPECT_EQ(stop->ending->cause, "stopped");
  EXPECT_FALSE(stop->ending->drain);  // the window being learned is abandoned
}

TEST(WindowCut, AFailureWinsOverEverythingAndNamesTheServerInConnectMode) {
  CutState s = afterStep(300);
  s.failure = "peer shutdown";
  s.reloaded = true;
  s.expected_vehicles = 0;
  s.done = true;
  auto cut = windowCut(s, kRules, users(10, 300, 10, 0));
  ASSERT_TRUE(cut && cut->ending);
  EXPECT_EQ(cut->name, "sumo_failed");
  EXPECT_EQ(cut->ending->cause, "sumo_failed");
  EXPECT_EQ(cut->ending->message, "peer shutdown");
  EXPECT_TRUE(cut->ending->drain);
  s.connect = true;  // SUMO's error on a joined server is still SUMO's
  EXPECT_EQ(windowCut(s, kRules, users(10, 300, 10, 0))->name, "sumo_failed");
  s.failure_kind = Failure::Closed;
  cut = windowCut(s, kRules, users(10, 300, 10, 0));
  EXPECT_EQ(cut->name, "server_closed");
  EXPECT_EQ(cut->ending->cause, "server_closed");
}

TEST(WindowCut, AClosedConnectionIsTheServersEndOnlyInConnectMode) {
  CutState s = afterStep(30);
  s.failure = "the server closed the connection during step 31";
  s.failure_kind = Failure::Closed;
  EXPECT_EQ(windowCut(s, kRules, users(10, 30, 10, 0))->name, "sumo_failed");  // a launched server died
  s.connect = true;
  EXPECT_EQ(windowCut(s, kRules, users(10, 30, 10, 0))->ending->cause, "server_closed");
}

TEST(WindowCut, ABrokenProtocolAndSilenceAreFaultsInBothModes) {
  for (const bool connect : {false, true}) {
    CutState s = afterStep(30);
    s.connect = connect;
    s.failure = "its answer to simulationStep (0x02) has length prefix 0";
    s.failure_kind = Failure::Protocol;
    auto cut = windowCut(s, kRules, users(10, 30, 10, 0));
    ASSERT_TRUE(cut && cut->ending);
    EXPECT_EQ(cut->name, "peer_protocol_error");
    EXPECT_EQ(cut->ending->cause, "peer_protocol_error");
    EXPECT_EQ(cut->ending->message, *s.failure);
    EXPECT_TRUE(cut->ending->drain);  // the learner still commits what is queued
    s.failure_kind = Failure::NoAnswer;
    cut = windowCut(s, kRules, users(10, 30, 10, 0));
    EXPECT_EQ(cut->name, "sumo_failed");
    EXPECT_EQ(cut->ending->cause, "sumo_failed");
  }
}

TEST(WindowCut, AReloadComesBeforeTheEndAndTheEndBeforeAnAbruptChange) {
  const WindowStats jump = users(5, 60, 20, 30);  // abrupt (mean 20 > 2 x 5)
  CutState s = afterStep(90);
  s.reloaded = true;
  s.expected_vehicles = 0;
  EXPECT_EQ(windowCut(s, kRules, jump)->name, "reloaded");
  EXPECT_FALSE(windowCut(s, kRules, jump)->ending);  // the stream goes on
  s.reloaded = false;
  const auto end = windowCut(s, kRules, jump);
  EXPECT_EQ(end->name, "end");
  EXPECT_EQ(end->ending->cause, "simulation_end");
  EXPECT_EQ(end->ending->message, "no vehicle is left or expected");
  s.expected_vehicles = 3;
  EXPECT_EQ(windowCut(s, kRules, jump)->name, "abrupt");
}

TEST(WindowCut, TheEndTimeCountsWithinHalfAStep) {
  CutState s = afterStep(10);
  s.end_s = 200.0;
  s.sim_time_s = 199.4;  // 199.9 < 200
  EXPECT_FALSE(windowCut(s, kRules, users(10, 10, 10, 0)));
  s.sim_time_s = 199.5;  // 200.0 >= 200
  const auto cut = windowCut(s, kRules, users(10, 10, 10, 0));
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->ending->message, "SUMO's end time");
  s.end_s.reset();  // no end time: only the vehicles end it
  s.sim_time_s = 1e9;
  EXPECT_FALSE(windowCut(s, kRules, users(10, 10, 10, 0)));
}

TEST(WindowCut, NoAbruptCutBeforeMinWindowStepsNorBeforeAStep) {
  const WindowStats jump = users(5, 30, 20, 30);  // abrupt after 60 steps
  ASSERT_TRUE(jump.abrupt(2.0, 5));
  CutState s = afterStep(59);
  EXPECT_FALSE(windowCut(s, kRules, jump));
  s.steps = 60;
  EXPECT_EQ(windowCut(s, kRules, jump)->name, "abrupt");
  s.stepped = false;  // the facts of a step not yet taken are not read
  s.expected_vehicles = 0;
  EXPECT_FALSE(windowCut(s, kRules, jump));
}

TEST(WindowCut, NoAbruptCutWhileAnEmptySimulationFillsUp) {
  // Joined at t = 0: the ground users rise from none (5 -> 20 after 60 steps is a jump).
  const WindowStats rise = users(5, 30, 20, 30);
  CutState s = afterStep(60);
  s.filling = true;
  EXPECT_FALSE(windowCut(s, kRules, rise));
  s.done = true;  // the window still ends by its length, and by every other rule
  EXPECT_EQ(windowCut(s, kRules, rise)->name, "length");
  s.done = false;
  s.expected_vehicles = 0;
  EXPECT_EQ(windowCut(s, kRules, rise)->name, "end");
  s.expected_vehicles = 20;
  s.filling = false;  // a later window (or one that began with users): the same jump cuts
  EXPECT_EQ(windowCut(s, kRules, rise)->name, "abrupt");
}

}  // namespace
}  // namespace uabs::live
