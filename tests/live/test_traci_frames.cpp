// The TraCI relay's framing checks (src/traffic/sumo/traci_frames.hpp) on hand-built
// answers: what SUMO sends passes, and each way of breaking the framing is named.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "traci_frames.hpp"

namespace uabs::traffic::sumo_detail {
namespace {

using Bytes = std::vector<unsigned char>;

void put32(Bytes& b, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<unsigned char>(v >> shift));
}

/// A status command: length, id, result, description.
Bytes status(int id, int result, const std::string& text = "") {
  Bytes b{static_cast<unsigned char>(1 + 1 + 1 + 4 + text.size()), static_cast<unsigned char>(id),
          static_cast<unsigned char>(result)};
  put32(b, static_cast<std::uint32_t>(text.size()));
  b.insert(b.end(), text.begin(), text.end());
  return b;
}

/// A command with `content` bytes of content, in the short or the extended length form.
Bytes command(int id, std::size_t content, bool extended = false) {
  Bytes b;
  if (extended) {
    b.push_back(0);
    put32(b, static_cast<std::uint32_t>(1 + 4 + 1 + content));
  } else {
    b.push_back(static_cast<unsigned char>(1 + 1 + content));
  }
  b.push_back(static_cast<unsigned char>(id));
  b.insert(b.end(), content, 0x07);
  return b;
}

Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Bytes count(std::uint32_t n) {
  Bytes b;
  put32(b, n);
  return b;
}

/// The problem answerProblem finds ("" when none) and the status it reads.
std::string problem(int request, const Bytes& body, int* status = nullptr) {
  int s = -2;
  const auto p = answerProblem(request, body.data(), body.size(), s);
  if (status != nullptr) *status = s;
  return p.value_or("");
}

TEST(TraciFrames, LengthPrefixesBelowTheShortestAnswerNegativeOrHugeAreRefused) {
  for (const std::int32_t bad : {0, 1, 4, 5, 10, -1, -2147483647 - 1}) EXPECT_TRUE(lengthProblem(bad)) << bad;
  EXPECT_FALSE(lengthProblem(11));  // 4 + a status with an empty description
  EXPECT_FALSE(lengthProblem(static_cast<std::int32_t>(kTraciMaxAnswer)));
  EXPECT_TRUE(lengthProblem(static_cast<std::int32_t>(kTraciMaxAnswer + 1)));
  EXPECT_NE(lengthProblem(0)->find("length prefix 0"), std::string::npos);
  EXPECT_NE(lengthProblem(-5)->find("negative"), std::string::npos);
  const unsigned char zero[4] = {0, 0, 0, 0};
  const unsigned char negative[4] = {0xff, 0xff, 0xff, 0xfb};
  EXPECT_EQ(messageLength(zero), 0);
  EXPECT_EQ(messageLength(negative), -5);
}

TEST(TraciFrames, AnswersAsSumoSendsThemPass) {
  int s = -2;
  EXPECT_EQ(problem(0x00, status(0x00, 0x00) + command(0x00, 4 + 4 + 10), &s), "");  // getVersion
  EXPECT_EQ(s, 0x00);
  EXPECT_EQ(problem(0x03, status(0x03, 0x00)), "");                                  // setOrder
  EXPECT_EQ(problem(0xab, status(0xab, 0x00) + command(0xbb, 1 + 4 + 6 + 1 + 8)), "");  // a simulation get
  EXPECT_EQ(problem(0xdb, status(0xdb, 0x00) + command(0xeb, 30, true)), "");         // a subscription
  EXPECT_EQ(problem(0xd4, status(0xd4, 0x00)), "");                                  // one without results
  EXPECT_EQ(problem(0x02, status(0x02, 0x00) + count(2) + command(0xeb, 40, true) + command(0xe4, 300, true)), "");
  EXPECT_EQ(problem(0x02, status(0x02, 0x00) + count(0)), "");
  EXPECT_EQ(problem(0xa4, status(0xa4, 0xff, "Vehicle 'x' is not known"), &s), "");  // SUMO's error is an answer
  EXPECT_EQ(s, 0xff);
}

TEST(TraciFrames, AStatusForAnotherCommandOrAnUnknownResultIsNamed) {
  EXPECT_EQ(problem(0x02, status(0x03, 0x00) + count(0)),
            "a status for setOrder (0x03) where one for simulationStep (0x02) was due");
  EXPECT_EQ(problem(0x02, status(0x02, 0x42) + count(0)), "an unknown status result 0x42");
  Bytes short_text = status(0x03, 0x00, "ok");
  short_text[0] = 7;  // room for no description
  EXPECT_EQ(problem(0x03, short_text), "a status description of 2 bytes in a command that has room for 0");
}

TEST(TraciFrames, CommandsMustFillTheMessageExactly) {
  EXPECT_NE(problem(0x03, status(0x03, 0x00) + Bytes{1}).find("shorter than its header"), std::string::npos);
  EXPECT_NE(problem(0x03, status(0x03, 0x00) + Bytes{9, 0x11}).find("runs past the message's end"), std::string::npos);
  EXPECT_NE(problem(0x03, status(0x03, 0x00) + Bytes{0, 0, 0}).find("cut extended length"), std::string::npos);
  EXPECT_EQ(problem(0x03, Bytes{}), "an empty message");
}

TEST(TraciFrames, AGetNeedsItsResponseCommandAndAStepItsAnnouncedResults) {
  EXPECT_EQ(problem(0xab, status(0xab, 0x00)), "no response command after the status of command 0xab");
  EXPECT_EQ(problem(0xab, status(0xab, 0x00) + command(0xbc, 4)),
            "a response command 0xbc to command 0xab where 0xbb was due");
  EXPECT_EQ(problem(0x02, status(0x02, 0x00) + count(3) + command(0xeb, 10)),
            "3 subscription results announced after simulationStep, 1 sent");
  EXPECT_EQ(problem(0x02, status(0x02, 0x00) + count(0xffffffffu)),
            "-1 subscription results announced after simulationStep, 0 sent");
  EXPECT_EQ(problem(0x02, status(0x02, 0x00) + Bytes{0, 0}),
            "no count of subscription results after the status of simulationStep");
}

TEST(TraciFrames, TheFirstCommandOfARequestInBothLengthForms) {
  const Bytes step = command(0x02, 8);
  EXPECT_EQ(firstCommand(step.data(), step.size()), 0x02);
  const Bytes subscribe = command(0xdb, 300, true);
  EXPECT_EQ(firstCommand(subscribe.data(), subscribe.size()), 0xdb);
  EXPECT_EQ(firstCommand(subscribe.data(), 3), -1);
  EXPECT_EQ(commandName(0x7f), "close (0x7f)");
  EXPECT_EQ(commandName(0xc4), "command 0xc4");
}

}  // namespace
}  // namespace uabs::traffic::sumo_detail
