// Numbers and keys of checkpoint metadata (string -> string): a double as
// its shortest round-trip text, that text read back, and a key that must be
// there, with the errors naming the key.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace motion {

// The shortest text that reads back as exactly `v` (std::to_chars).
std::string metadata_number_text(double v);

// The values' texts joined by commas ("" for none).
std::string metadata_number_list(const std::vector<double>& values);

// `text` as a double; std::invalid_argument "metadata '<key>': '<text>' is not a number" otherwise.
double parse_metadata_number(const std::string& text, const std::string& key);

// The value of `key`; std::invalid_argument "metadata '<key>' is missing" without it.
const std::string& required_metadata(const std::map<std::string, std::string>& metadata, const std::string& key);

}  // namespace motion
