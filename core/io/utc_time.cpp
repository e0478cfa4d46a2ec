#include "core/io/utc_time.h"

#include <ctime>

namespace motion {

namespace {

std::string utc_time(const char* format) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

}  // namespace

std::string now_utc() { return utc_time("%Y-%m-%dT%H:%M:%SZ"); }

std::string compact_utc_time() { return utc_time("%Y%m%dT%H%M%SZ"); }

}  // namespace motion
