// motiond's text log lines,
//   2026-12-13T18:00:00.123 info rpc id=1 method=Classify status=OK ...
// with control characters in the message escaped (client_text.h), so one
// call is one line however its strings look.
#pragma once

#include <spdlog/formatter.h>

#include <memory>

namespace motion::server {

// The formatter for spdlog::set_formatter (local time, level coloured on a terminal).
std::unique_ptr<spdlog::formatter> make_text_log_formatter();

}  // namespace motion::server
