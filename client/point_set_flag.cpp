#include "client/point_set_flag.h"

#include <stdexcept>

#include "core/mocap/naming/point_sets.h"

namespace motion::client {

void add_point_set_option(CLI::App& command, std::string& point_set, const std::string& what) {
  command
      .add_option(
          "--point-set", point_set,
          "what " + what + " points are: markers (the default), kinect-v2 or mediapipe-pose (docs/point-sets.md)")
      ->check([](const std::string& name) {
        try {
          parse_point_set(name);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
}

}  // namespace motion::client
