#include "core/mocap/naming/markers.h"

namespace motion {

const std::vector<int>& cluster_markers(MarkerCluster cluster) {
  static const std::vector<int> upper = {0, 1, 2, 3, 4, 5, 6};
  static const std::vector<int> centre = {4, 5, 6, 11, 12};
  static const std::vector<int> lower = {4, 7, 8, 9, 10, 13, 14};
  switch (cluster) {
    case MarkerCluster::kUpper:
      return upper;
    case MarkerCluster::kCentre:
      return centre;
    case MarkerCluster::kLower:
      break;
  }
  return lower;
}

std::vector<int64_t> cluster_features(MarkerCluster cluster) {
  std::vector<int64_t> features;
  for (int m : cluster_markers(cluster)) {
    for (int a = 0; a < 3; ++a) features.push_back(3 * m + a);
  }
  return features;
}

}  // namespace motion
