#include "core/io/metadata_numbers.h"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace motion {

std::string metadata_number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string metadata_number_list(const std::vector<double>& values) {
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) s += ',';
    s += metadata_number_text(values[i]);
  }
  return s;
}

double parse_metadata_number(const std::string& text, const std::string& key) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw std::invalid_argument("metadata '" + key + "': '" + text + "' is not a number");
  }
  return v;
}

const std::string& required_metadata(const std::map<std::string, std::string>& metadata, const std::string& key) {
  const auto it = metadata.find(key);
  if (it == metadata.end()) throw std::invalid_argument("metadata '" + key + "' is missing");
  return it->second;
}

}  // namespace motion
