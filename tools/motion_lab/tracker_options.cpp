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
  struct Flag {
    const char* name;
    double sim::TrackerOptions::*field;
    const char* help;
  };
  static constexpr Flag kFlags[] = {
      {"--tracker-rate", &sim::TrackerOptions::rate_hz, "tracker frames per second"},
      {"--tracker-noise", &sim::TrackerOptions::noise_m,
       "sd per coordinate (m) of a joint seen unoccluded at the reference distance"},
      {"--tracker-noise-growth", &sim::TrackerOptions::noise_growth_per_m,
       "noise growth per metre beyond the reference distance"},
      {"--tracker-occlusion", &sim::TrackerOptions::occluded_noise_factor,
       "noise factor of joints hidden by the torso or the bowl"},
      {"--tracker-max-noise", &sim::TrackerOptions::max_noise_m, "cap of a joint's noise sd (m)"},
      {"--tracker-jitter", &sim::TrackerOptions::jitter_s,
       "sd (s) of each frame's sampling time around its nominal time"},
      {"--tracker-drops", &sim::TrackerOptions::drop_fraction, "share of frames without a body"},
      {"--tracker-swaps", &sim::TrackerOptions::swap_rate_hz, "left/right confusions per second (0.1-0.4 s each)"},
      {"--tracker-lost-limbs", &sim::TrackerOptions::lost_limb_rate_hz, "limbs lost per second (0.2-1 s each)"},
      {"--tracker-bowl-noise", &sim::TrackerOptions::bowl_noise_m, "sd per coordinate (m) of the detected bowl centre"},
      {"--tracker-bowl-drops", &sim::TrackerOptions::bowl_drop_fraction, "share of frames without a bowl detection"},
      {"--tracker-camera-distance", &sim::TrackerOptions::camera_distance_m,
       "camera distance (m) in front of the start position"},
      {"--tracker-camera-height", &sim::TrackerOptions::camera_height_m, "camera height (m) above the floor"},
  };
  for (const Flag& f : kFlags) cmd.add_option(f.name, tracker.*f.field, f.help)->capture_default_str();
  cmd.parse_complete_callback([&tracker] {
    try {
      sim::check_tracker_options(tracker);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--tracker-*", e.what());
    }
  });
}

}  // namespace motion::lab
