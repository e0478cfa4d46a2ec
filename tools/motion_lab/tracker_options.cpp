#include "tools/motion_lab/tracker_options.h"

#include <string>

namespace motion::lab {

void add_tracker_options(CLI::App& cmd, sim::TrackerOptions& tracker) {
  cmd.add_option_function<std::string>(
         "--point-set",
         [&tracker](const std::string& name) {
           try {
             tracker.point_set = parse_point_set(name);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--point-set", e.what());
           }
         },
         "markers (skin markers, the default) or a body tracker's joints: kinect-v2 or mediapipe-pose (the trial "
         "files' columns are the set's points and BOWL; with --data, the set the files hold; the models read a "
         "tracker's trials as their virtual markers; docs/point-sets.md)")
      ->default_str("markers");
  const auto add = [&cmd](const char* name, double& value, const char* help) {
    cmd.add_option(name, value, help)->capture_default_str();
  };
  add("--tracker-rate", tracker.rate_hz, "tracker frames per second");
  add("--tracker-noise", tracker.noise_m, "sd per coordinate (m) of a joint seen unoccluded at the reference distance");
  add("--tracker-noise-growth", tracker.noise_growth_per_m, "noise growth per metre beyond the reference distance");
  add("--tracker-occlusion", tracker.occluded_noise_factor, "noise factor of joints hidden by the torso or the bowl");
  add("--tracker-max-noise", tracker.max_noise_m, "cap of a joint's noise sd (m)");
  add("--tracker-jitter", tracker.jitter_s, "sd (s) of each frame's sampling time around its nominal time");
  add("--tracker-drops", tracker.drop_fraction, "share of frames without a body");
  add("--tracker-swaps", tracker.swap_rate_hz, "left/right confusions per second (0.1-0.4 s each)");
  add("--tracker-lost-limbs", tracker.lost_limb_rate_hz, "limbs lost per second (0.2-1 s each)");
  add("--tracker-bowl-noise", tracker.bowl_noise_m, "sd per coordinate (m) of the detected bowl centre");
  add("--tracker-bowl-drops", tracker.bowl_drop_fraction, "share of frames without a bowl detection");
  add("--tracker-camera-distance", tracker.camera_distance_m, "camera distance (m) in front of the start position");
  add("--tracker-camera-height", tracker.camera_height_m, "camera height (m) above the floor");
  cmd.parse_complete_callback([&tracker] {
    try {
      sim::check_tracker_options(tracker);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--tracker-*", e.what());
    }
  });
}

}  // namespace motion::lab
