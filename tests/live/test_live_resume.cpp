// The live loop on scripted traffic across restarts (a stream resumed where it stopped,
// pending windows learned first) and with a learner slower than the loop (docs/live.md,
// "When it cannot keep up"). What Live.Resume and Live.Lag check through SUMO.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <set>

#include "live_loop_support.hpp"
#include "uabs/core/build_info.hpp"
#include "uabs/core/error.hpp"

namespace uabs::live {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using traffic::ScriptedLiveConfig;

using support::checkpointTasks;

/// The toy preset with T = `steps` over 8 scripted ground users; `after_step` sees the
/// source's steps (from its reset, the warm-up's included).
LiveOptions options(const fs::path& state, int steps, std::vector<std::string> extra,
                    std::function<void(int)> after_step = {}) {
  std::vector<std::string> o{"live.window_steps=" + std::to_string(steps), "live.min_window_steps=30", "live.episodes=2",
                             "live.warmup_s=0", "live.area_size=null", "comps.meta_iterations=20"};
  o.insert(o.end(), extra.begin(), extra.end());
  ScriptedLiveConfig c;
  c.area = support::kToyArea;
  c.vehicles = traffic::scriptedCrowd("gue", 8, support::kToyArea, 0, 100000);
  c.after_step = std::move(after_step);
  return support::scriptedOptions(state, std::move(o), 11, std::move(c));
}

std::vector<json> lines(const fs::path& state, const std::string& file) { return support::liveLines(state, file); }

std::vector<int> windowsOf(const std::vector<json>& lines, bool skipped) {
  std::vector<int> out;
  for (const auto& l : lines)
    if (l.value("skipped", false) == skipped) out.push_back(l.at("window").get<int>());
  return out;
}


TEST(LiveResume, AStoppedStreamResumesWhereItStoppedAndLearnsItsPendingWindowFirst) {
  const auto state = test::freshDir("live_resume");
  const std::vector<std::string> sync{"live.synchronous=true"};
  LiveOptions first = options(state, 60, sync);
  first.windows = 3;
  ASSERT_EQ(runLive(first).learned_total, 3);

  // Restarted: the stream fast-forwards 180 s; a stop 40 steps into window 3 leaves it pending.
  std::atomic<bool> stop{false};
  LiveOptions second = options(state, 60, sync, [&stop](int step) {
    if (step == 180 + 40) stop = true;
  });
  second.stop = &stop;
  const LiveResult stopped = runLive(second);
  EXPECT_EQ(stopped.end, "stopped");
  EXPECT_EQ(stopped.windows_learned, 0);
  auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 4u);
  EXPECT_EQ(windows[3]["window"], 3);
  EXPECT_EQ(windows[3]["cut"], "stopped");
  EXPECT_EQ(windows[3]["steps"], 40);
  EXPECT_EQ(windows[3]["sim_begin_s"], windows[2]["sim_end_s"]);  // the same stream, fast-forwarded
  EXPECT_TRUE(fs::exists(state / "windows" / "window-000003.json"));
  auto runs = lines(state, "run.jsonl");
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[2]["build"]["git"], buildInfo()["git"].get<std::string>());  // every start names its build
  EXPECT_EQ(runs[2]["resumed"], json({{"learned", 3}, {"last_learned_window", 2}, {"next_window", 3},
                                      {"elapsed_s", 180.0}, {"pending_windows", 0}}));

  LiveOptions third = options(state, 60, sync);
  third.windows = 2;
  const LiveResult resumed = runLive(third);
  EXPECT_EQ(resumed.windows_learned, 3);  // the pending window 3, then 4 and 5
  EXPECT_EQ(resumed.learned_total, 6);
  runs = lines(state, "run.jsonl");
  EXPECT_EQ(runs[4]["resumed"], json({{"learned", 3}, {"last_learned_window", 2}, {"next_window", 4},
                                      {"elapsed_s", 220.0}, {"pending_windows", 1}}));
  windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 6u);
  for (int w = 0; w < 6; ++w) EXPECT_EQ(windows[static_cast<std::size_t>(w)]["window"], w);
  EXPECT_EQ(windows[4]["sim_begin_s"], windows[3]["sim_end_s"]);
  const auto tasks = lines(state, "tasks.jsonl");
  EXPECT_EQ(windowsOf(tasks, false), (std::vector<int>{0, 1, 2, 3, 4, 5}));  // each once, in order
  EXPECT_EQ(checkpointTasks(state), 6);
  EXPECT_EQ(tasks[3]["live_packets"], windows[3]["packets"]);
  EXPECT_EQ(tasks[3]["methods"]["comps"]["packets"], windows[3]["packets"]);  // replayed after the restart
  EXPECT_TRUE(fs::is_empty(state / "windows"));
}

/// The windows' lines without what depends on the wall clock or on where a restart began
/// (the learner's lag, the run's fast-forward sumo.warmup_s), for comparing two streams
/// window by window.
std::vector<json> flownWindows(const fs::path& state) {
  std::vector<json> out;
  for (auto w : lines(state, "windows.jsonl")) {
    for (const char* key : {"lag", "wall_s", "step_latency_ms", "late_steps", "waited_s"}) w.erase(key);
    w["sumo"].erase("warmup_s");
    out.push_back(std::move(w));
  }
  return out;
}

TEST(LiveResume, AStopBetweenWindowsRecordsNoEmptyWindowAndTheRestartFliesAsIfUninterrupted) {
  const std::vector<std::string> sync{"live.synchronous=true"};
  const auto reference = test::freshDir("live_resume_ref");
  for (int run = 0; run < 2; ++run) {
    LiveOptions o = options(reference, 60, sync);
    o.windows = 3;
    ASSERT_EQ(runLive(o).end, "windows");
  }
  const auto state = test::freshDir("live_resume_between");
  LiveOptions first = options(state, 60, sync);
  first.windows = 3;
  ASSERT_EQ(runLive(first).learned_total, 3);
  // Restarted: 180 s fast-forwarded, window 3 flown whole, the stop raised on its last step.
  std::atomic<bool> stop{false};
  LiveOptions second = options(state, 60, sync, [&stop](int step) {
    if (step == 240) stop = true;
  });
  second.stop = &stop;
  const LiveResult stopped = runLive(second);
  EXPECT_EQ(stopped.end, "stopped");
  EXPECT_EQ(stopped.windows_flown, 1);  // window 3, and no window 4 of zero steps
  auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 4u);
  EXPECT_EQ(windows[3]["cut"], "length");
  EXPECT_EQ(windows[3]["steps"], 60);
  LiveOptions third = options(state, 60, sync);
  third.windows = 2;
  ASSERT_EQ(runLive(third).end, "windows");
  const auto got = flownWindows(state), want = flownWindows(reference);
  ASSERT_EQ(got.size(), 6u);
  ASSERT_EQ(want.size(), 6u);
  for (std::size_t w = 0; w < 6; ++w) EXPECT_EQ(got[w], want[w]) << "window " << w;
  EXPECT_EQ(checkpointTasks(state), 6);
}

TEST(LiveResume, AStateWhoseLearnerStateWasRemovedIsRefusedNotStartedOver) {
  const auto state = test::freshDir("live_resume_pruned");
  LiveOptions first = options(state, 60, {"live.synchronous=true"});
  first.windows = 2;
  ASSERT_EQ(runLive(first).learned_total, 2);
  for (const char* learner_state : {"checkpoint.json", "checkpoints", "store"}) fs::remove_all(state / learner_state);
  LiveOptions again = options(state, 60, {"live.synchronous=true"});
  again.windows = 1;
  try {
    runLive(again);
    FAIL() << "a stream with 2 learned windows and no learner state went on";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), (state / "checkpoint.json").string());
    EXPECT_NE(std::string(e.what()).find("records 2 learned windows"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lines(state, "windows.jsonl").size(), 2u);  // nothing flown, nothing recorded lost
  EXPECT_EQ(lines(state, "tasks.jsonl").size(), 2u);
}

TEST(LiveLag, ASlowLearnerNeitherSlowsTheLoopNorLearnsMoreThanItsBacklog) {
  const auto state = test::freshDir("live_lag");
  constexpr int kWindows = 6, kBacklog = 1;
  constexpr double kDelay = 1.5;  // s per window: the loop flies all windows before the learner's first
  LiveOptions o = options(state, 30,
                          {"live.synchronous=false", "live.learner_delay_s=" + std::to_string(kDelay),
                           "live.max_backlog=" + std::to_string(kBacklog)});
  o.windows = kWindows;
  const LiveResult r = runLive(o);
  EXPECT_EQ(r.windows_flown, kWindows);
  const auto end = lines(state, "run.jsonl").back();
  ASSERT_LT(end["loop_s"].get<double>(), kDelay) << "the loop waited for the learner";
  // At most the window being learned and kBacklog waiting: the rest are skipped.
  EXPECT_EQ(r.learned_total, kBacklog + 1);
  EXPECT_EQ(r.windows_skipped, kWindows - kBacklog - 1);
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), static_cast<std::size_t>(kWindows));
  for (int w = 0; w < kWindows; ++w) {
    const auto& lag = windows[static_cast<std::size_t>(w)]["lag"];
    EXPECT_EQ(windows[static_cast<std::size_t>(w)]["policy"]["version"], 0);  // nothing handed over yet
    EXPECT_EQ(lag["learned"], 0);
    EXPECT_EQ(lag["last_learned_window"], -1);
    EXPECT_EQ(lag["windows_behind"], w + 1);
    if (w >= 2) {  // the window flown, and one or two waiting (one when the learner took window 0 already)
      EXPECT_GE(lag["queued"].get<int>(), 2);
      EXPECT_LE(lag["queued"].get<int>(), kBacklog + 2);
    }
  }
  EXPECT_EQ(windows.back()["lag"]["skipped_total"], kWindows - kBacklog - 2);  // before the last push
  const auto tasks = lines(state, "tasks.jsonl");
  const auto learned = windowsOf(tasks, false), skipped = windowsOf(tasks, true);
  EXPECT_EQ(learned.size(), static_cast<std::size_t>(kBacklog + 1));
  EXPECT_TRUE(std::is_sorted(learned.begin(), learned.end()));
  std::set<int> all(learned.begin(), learned.end());
  all.insert(skipped.begin(), skipped.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kWindows));  // each window learned or skipped, once
  EXPECT_EQ(learned.back(), kWindows - 1);                     // the newest is never the one skipped
  EXPECT_EQ(checkpointTasks(state), kBacklog + 1);
}

}  // namespace
}  // namespace uabs::live
