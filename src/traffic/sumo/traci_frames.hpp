#pragma once
/// \file traci_frames.hpp (internal)
/// The TraCI framing checks of the relay (traci_relay.hpp), as pure functions (SUMO-free).
///
/// A TraCI message is a 4-byte big-endian length (counting itself) and then commands; a
/// command is a length byte (or 0 and a 4-byte length), counting the length field(s), then
/// a command id and its content. A server answers each request message with a message whose
/// first command is the status of the request's command (same id; result 0x00 ok, 0x01 not
/// implemented, 0xff error; a string); an ok get (0xa0-0xaf) or getVersion (0x00) is followed
/// by its response command (id + 0x10; getVersion: 0x00), an ok subscription may be; an ok
/// simulationStep by a 4-byte count of subscription results and that many commands.
/// SUMO's client library asserts (aborts) on a length below 5 and trusts the rest; these
/// checks refuse everything that is not such an answer before it gets there.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace uabs::traffic::sumo_detail {

/// The shortest answer: 4 length bytes and a status command with an empty string.
inline constexpr std::int64_t kTraciMinAnswer = 4 + 1 + 1 + 1 + 4;
/// The longest answer the relay accepts [bytes] (real ones are a few MB at most).
inline constexpr std::int64_t kTraciMaxAnswer = std::int64_t{256} << 20;

/// The total length a message's 4 prefix bytes give (signed, as SUMO reads it).
std::int32_t messageLength(const unsigned char* prefix);

/// Why an answer's length prefix `total` is refused, or none.
std::optional<std::string> lengthProblem(std::int32_t total);

/// The id of the first command of a request (the message without its length prefix), or
/// -1 if it has none.
int firstCommand(const unsigned char* body, std::size_t size);

/// Why `body` (an answer without its length prefix) is not an answer to a request whose
/// first command is `command`, or none. `status` gets the status result (0x00 ok, ...).
std::optional<std::string> answerProblem(int command, const unsigned char* body, std::size_t size, int& status);

/// "simulationStep (0x02)", "command 0xab".
std::string commandName(int command);

}  // namespace uabs::traffic::sumo_detail
