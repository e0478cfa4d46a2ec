#include "core/io/comma_list.h"

namespace motion {

std::string join_list(const std::vector<std::string>& items, std::string_view separator) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += separator;
    s += items[i];
  }
  return s;
}

std::vector<std::string> split_commas(std::string_view text, EmptyItems empty) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    const std::string_view item = text.substr(begin, comma == std::string_view::npos ? comma : comma - begin);
    if (empty == EmptyItems::kKeep || !item.empty()) out.emplace_back(item);
    if (comma == std::string_view::npos) return out;
    begin = comma + 1;
  }
}

}  // namespace motion
