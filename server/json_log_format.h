// motiond's --log-json output: one JSON object per line,
//   {"time":"2026-12-13T18:00:00.123456Z","level":"info","logger":"motiond","msg":"..."}
// with the message escaped as a JSON string (RFC 8259 section 7: quote,
// backslash and control characters), so any message (a peer address, a
// user's marker name with a quote in it, an exception text) stays one valid
// JSON object that log shippers can parse.
#pragma once

#include <spdlog/formatter.h>

#include <memory>
#include <string>
#include <string_view>

namespace motion::server {

// Appends `text` to `out` as the inside of a JSON string (no quotes around).
// Bytes >= 0x80 are copied as they are (messages are UTF-8).
void append_json_escaped(std::string_view text, std::string& out);

// The formatter for spdlog::set_formatter (times in UTC).
std::unique_ptr<spdlog::formatter> make_json_log_formatter();

}  // namespace motion::server
