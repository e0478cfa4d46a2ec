// The canonical 16 markers (../shared/spec/markers.md): order, names and the
// classifier's clusters. A sequence frame is 48 values, column 3*m + a for
// marker m and axis a (x, y, z).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace motion {

inline constexpr int kMarkerCount = 16;
inline constexpr int kFeatureCount = 3 * kMarkerCount;  // 48

inline constexpr std::array<std::string_view, kMarkerCount> kMarkerNames = {
    "LFHD", "RFHD", "LBHD", "RBHD", "C7",   "LSHO", "RSHO", "LASI",
    "RASI", "LPSI", "RPSI", "LHND", "RHND", "LTOE", "RTOE", "BOWL"};

enum class MarkerCluster { kUpper = 0, kCentre = 1, kLower = 2 };

// Marker indices of a cluster, in the spec's order.
const std::vector<int>& cluster_markers(MarkerCluster cluster);
// Feature columns (3*m + a) of a cluster: 21, 15 and 21 of them.
std::vector<int64_t> cluster_features(MarkerCluster cluster);

}  // namespace motion
