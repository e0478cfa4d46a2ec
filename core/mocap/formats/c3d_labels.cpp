#include "core/mocap/formats/c3d_labels.h"

#include <set>
#include <string_view>

#include "core/mocap/naming/subject_prefix.h"

namespace motion::c3d {

std::string trimmed_text(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\0' || c == '\t'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return std::string(s);
}

namespace {

std::string index_name(int64_t i) { return "point" + std::to_string(i + 1); }

// The name of each point before duplicates are resolved.
std::vector<std::string> base_names(const std::vector<StoredLabel>& labels, int64_t points,
                                    std::vector<std::string>& warnings) {
  std::vector<std::string> names;
  for (int64_t i = 0; i < points; ++i) {
    if (i >= static_cast<int64_t>(labels.size())) {
      names.push_back(index_name(i));
      continue;
    }
    const StoredLabel& label = labels[static_cast<std::size_t>(i)];
    std::string name = trimmed_text(strip_subject_prefix(trimmed_text(label.text)));
    if (name.empty()) {
      name = index_name(i);
      warnings.push_back("byte " + std::to_string(label.offset) + ": the label of point " + std::to_string(i + 1) +
                         " is empty; it is named '" + name + "'");
    }
    names.push_back(name);
  }
  if (static_cast<int64_t>(labels.size()) < points) {
    warnings.push_back("the file has " + std::to_string(labels.size()) + " point labels for " + std::to_string(points) +
                       " points; points " + std::to_string(labels.size() + 1) + " to " + std::to_string(points) +
                       " are named by their index (" + index_name(points - 1) + ")");
  }
  return names;
}

}  // namespace

std::vector<std::string> point_names(const std::vector<StoredLabel>& labels, int64_t points,
                                     std::vector<std::string>& warnings) {
  std::vector<std::string> names = base_names(labels, points, warnings);
  const std::set<std::string> all(names.begin(), names.end());
  std::set<std::string> taken;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (taken.insert(names[i]).second) continue;
    std::string renamed;
    for (int k = 2;; ++k) {
      renamed = names[i] + "_" + std::to_string(k);
      if (all.count(renamed) == 0 && taken.count(renamed) == 0) break;
    }
    std::size_t first = 0;
    while (names[first] != names[i]) ++first;
    const std::string where = i < labels.size() ? "byte " + std::to_string(labels[i].offset) + ": " : "";
    warnings.push_back(where + "points " + std::to_string(first + 1) + " and " + std::to_string(i + 1) +
                       " share the label '" + names[i] + "'; point " + std::to_string(i + 1) + " is named '" + renamed +
                       "'");
    taken.insert(renamed);
    names[i] = renamed;
  }
  return names;
}

}  // namespace motion::c3d
