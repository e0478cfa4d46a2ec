// Lists of names written as one comma-separated string: checkpoint metadata
// ("heavy,heavier,heaviest"), provenance ("P03,P05,P08"), command-line
// options ("weight,balance,size") and messages ("heavy, heavier, heaviest").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace motion {

// "a" + separator + "b" + ...; "" for an empty list.
std::string join_list(const std::vector<std::string>& items, std::string_view separator = ",");

enum class EmptyItems { kKeep, kSkip };

// Splits on ','. kKeep returns every item ("a,,b" -> a, "", b; "" -> none),
// so join_list(split_commas(s)) == s for metadata; kSkip drops empty ones
// (user input such as "weight,,balance,").
std::vector<std::string> split_commas(std::string_view text, EmptyItems empty = EmptyItems::kKeep);

}  // namespace motion
