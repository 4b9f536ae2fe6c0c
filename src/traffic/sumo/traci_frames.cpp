// The TraCI framing checks of the relay (traci_frames.hpp).
#include "traci_frames.hpp"

#include <cstdio>

namespace uabs::traffic::sumo_detail {

namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

std::string hex(int v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", v & 0xff);
  return buf;
}

/// One command of a message: its id, where its content begins and where it ends.
struct Command {
  int id = -1;
  std::size_t content = 0;
  std::size_t end = 0;
};

/// The command at `pos` of `body`, or why there is none (offsets count the length prefix).
std::optional<std::string> nextCommand(const unsigned char* body, std::size_t size, std::size_t pos, Command& c) {
  std::size_t head = 1;
  std::uint64_t length = body[pos];
  if (length == 0) {
    if (pos + 5 > size) return "the command at byte " + std::to_string(pos + 4) + " has a cut extended length";
    length = be32(body + pos + 1);
    head = 5;
  }
  if (length < head + 1)
    return "the command at byte " + std::to_string(pos + 4) + " has length " + std::to_string(length) + " (shorter than its header)";
  if (pos + length > size)
    return "the command at byte " + std::to_string(pos + 4) + " (length " + std::to_string(length) +
           ") runs past the message's end (" + std::to_string(size + 4) + " bytes)";
  c.id = body[pos + head];
  c.content = pos + head + 1;
  c.end = pos + static_cast<std::size_t>(length);
  return std::nullopt;
}

/// The commands from `pos` to the end: whole commands, `count` of them.
std::optional<std::string> wholeCommands(const unsigned char* body, std::size_t size, std::size_t pos, int& count) {
  count = 0;
  Command c;
  while (pos < size) {
    if (auto problem = nextCommand(body, size, pos, c)) return problem;
    pos = c.end;
    ++count;
  }
  return std::nullopt;
}

/// An ok answer after its status (at `pos`): what must follow for `command`.
std::optional<std::string> okContent(int command, const unsigned char* body, std::size_t size, std::size_t pos) {
  int count = 0;
  if (command == 0x02) {
    if (pos + 4 > size) return std::string("no count of subscription results after the status of simulationStep");
    const auto announced = static_cast<std::int32_t>(be32(body + pos));
    if (auto problem = wholeCommands(body, size, pos + 4, count)) return problem;
    if (announced != count)
      return std::to_string(announced) + " subscription results announced after simulationStep, " + std::to_string(count) + " sent";
    return std::nullopt;
  }
  const bool get = command == 0x00 || (command >= 0xa0 && command <= 0xaf);
  const bool subscription = (command >= 0xd0 && command <= 0xdf) || (command >= 0x80 && command <= 0x8f);
  if ((get || subscription) && pos < size) {
    Command r;
    if (auto problem = nextCommand(body, size, pos, r)) return problem;
    const int due = command == 0x00 ? 0x00 : command + 0x10;
    if (r.id != due) return "a response command " + hex(r.id) + " to " + commandName(command) + " where " + hex(due) + " was due";
    pos = r.end;
  } else if (get) {
    return "no response command after the status of " + commandName(command);
  }
  return wholeCommands(body, size, pos, count);
}

}  // namespace

std::int32_t messageLength(const unsigned char* prefix) { return static_cast<std::int32_t>(be32(prefix)); }

std::optional<std::string> lengthProblem(std::int32_t total) {
  if (total < 0) return "a negative length prefix (" + std::to_string(total) + ")";
  if (total < kTraciMinAnswer)
    return "length prefix " + std::to_string(total) + " (the shortest TraCI answer has " + std::to_string(kTraciMinAnswer) + " bytes)";
  if (total > kTraciMaxAnswer)
    return "length prefix " + std::to_string(total) + " (more than the " + std::to_string(kTraciMaxAnswer >> 20) +
           " MiB uabs accepts)";
  return std::nullopt;
}

int firstCommand(const unsigned char* body, std::size_t size) {
  if (size < 2) return -1;
  if (body[0] != 0) return body[1];
  return size >= 6 ? body[5] : -1;
}

std::optional<std::string> answerProblem(int command, const unsigned char* body, std::size_t size, int& status) {
  status = -1;
  Command st;
  if (size == 0) return std::string("an empty message");
  if (auto problem = nextCommand(body, size, 0, st)) return problem;
  if (st.id != command) return "a status for " + commandName(st.id) + " where one for " + commandName(command) + " was due";
  if (st.end - st.content < 5) return "a status command too short for its result and description";
  const int result = body[st.content];
  if (result != 0x00 && result != 0x01 && result != 0xff) return "an unknown status result " + hex(result);
  const std::uint64_t text = be32(body + st.content + 1);
  if (st.content + 5 + text != st.end)
    return "a status description of " + std::to_string(text) + " bytes in a command that has room for " +
           std::to_string(st.end - st.content - 5);
  status = result;
  if (result != 0x00) {
    int count = 0;
    return wholeCommands(body, size, st.end, count);
  }
  return okContent(command, body, size, st.end);
}

std::string commandName(int command) {
  switch (command) {
    case 0x00: return "getVersion (0x00)";
    case 0x01: return "load (0x01)";
    case 0x02: return "simulationStep (0x02)";
    case 0x03: return "setOrder (0x03)";
    case 0x7f: return "close (0x7f)";
    default: return "command " + hex(command);
  }
}

}  // namespace uabs::traffic::sumo_detail
