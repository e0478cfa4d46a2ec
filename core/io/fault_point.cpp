#include "core/io/fault_point.h"

#include <signal.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace motion {

FaultPointSetting parse_fault_point_setting(std::string_view value) {
  FaultPointSetting setting;
  const std::size_t colon = value.rfind(':');
  setting.name = value.substr(0, colon);
  if (colon == std::string_view::npos) return setting;
  const std::string_view count = value.substr(colon + 1);
  const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), setting.hit);
  if (error != std::errc() || end != count.data() + count.size() || setting.hit < 1) {
    throw std::invalid_argument("MOTION_FAULT_POINT '" + std::string(value) +
                                "': the hit after ':' must be a whole number >= 1");
  }
  return setting;
}

void fault_point(std::string_view name) {
  const char* value = std::getenv("MOTION_FAULT_POINT");
  if (value == nullptr) return;
  FaultPointSetting setting;
  try {
    setting = parse_fault_point_setting(value);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "fault point %.*s: %s; not fired\n", static_cast<int>(name.size()), name.data(), e.what());
    return;
  }
  if (setting.name != name) return;
  static std::mutex mutex;
  static std::map<std::string, long, std::less<>> hits;
  std::lock_guard lock(mutex);
  if (++hits[std::string(name)] != setting.hit) return;
  std::fprintf(stderr, "fault point %.*s (hit %ld): SIGKILL\n", static_cast<int>(name.size()), name.data(),
               setting.hit);
  ::kill(::getpid(), SIGKILL);
}

}  // namespace motion
