// Text a client sent, as it may appear in a status message or a log line:
// cut to a bounded length and with control characters escaped, so a 1 MB
// label name costs the client a short echo and a value with a newline can
// never write a second, forged line into a text log.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace motion::server {

// Bytes of one client string echoed in a status or log line.
inline constexpr std::size_t kMaxEchoedBytes = 64;
// Bytes of a whole status message (its end is cut beyond that).
inline constexpr std::size_t kMaxStatusBytes = 1024;

// Appends `text` with control characters escaped: \n \r \t as such, the other
// bytes below 0x20 and 0x7f as \xNN, and a backslash doubled (so an escape in
// the output always came from the escaper). Bytes >= 0x80 are kept (UTF-8).
void append_control_escaped(std::string_view text, std::string& out);

// The first max_bytes of `text` (cut at a UTF-8 character boundary),
// control-escaped, followed by "... (N bytes)" when it was cut.
std::string client_text(std::string_view text, std::size_t max_bytes = kMaxEchoedBytes);

// A number as the shortest text that reads back as the same double ("0.1",
// "1e-300", "0.09999999999"; whole numbers below 1e15 as integers, "100000"),
// so a refusal shows the value that was refused.
std::string number_text(double value);

// `message` cut to kMaxStatusBytes (with "... (N bytes)" when cut), with any
// control character left in it as \xNN: the last guard of every status.
std::string bounded_status_message(const std::string& message);

}  // namespace motion::server
