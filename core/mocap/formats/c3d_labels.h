// The marker names the C3D reader gives its points, from the labels of
// POINT:LABELS, LABELS2, ... as BTK and ezc3d keep them:
//   - a label is trimmed of spaces and NULs and stripped of a subject prefix
//     ("AbcdeFghijk:RASI" -> "RASI");
//   - an empty label, or a point beyond the last label, is named by its
//     1-based index: "point7";
//   - a label used before keeps its place with a suffix: the second "RKNE"
//     becomes "RKNE_2" (the next free _k, k >= 2, that no other point uses).
// Every rename is a warning ("byte N: ..." where the label is stored).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace motion::c3d {

struct StoredLabel {
  std::string text;        // as stored, padding included
  std::size_t offset = 0;  // its byte offset in the file
};

// `s` without leading and trailing spaces, tabs and NULs (C3D's padding).
std::string trimmed_text(std::string_view s);

// One name per point, unique. `points` >= 0; labels beyond `points` are ignored.
std::vector<std::string> point_names(const std::vector<StoredLabel>& labels, int64_t points,
                                     std::vector<std::string>& warnings);

}  // namespace motion::c3d
