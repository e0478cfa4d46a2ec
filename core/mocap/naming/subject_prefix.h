// Vicon writes marker names as "<subject>:<marker>" ("ADL001:RSHO1"); the
// program keeps only the marker part.
#pragma once

#include <string_view>

namespace motion {

// The text after the last ':' ("ADL001:RSHO1" -> "RSHO1"); names without a
// prefix are returned unchanged.
inline std::string_view strip_subject_prefix(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

}  // namespace motion
