// Timestamps for logs and model provenance.
#pragma once

#include <string>

namespace motion {

// The current time, UTC, as 2026-12-14T01:10:55Z (thread-safe).
std::string now_utc();
// The same without separators, for names: 20261214T011055Z.
std::string compact_utc_time();

}  // namespace motion
