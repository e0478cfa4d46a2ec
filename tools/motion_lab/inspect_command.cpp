// motion-lab inspect: what is in a trial file (Vicon CSV, C3D or trial JSON),
// with the warnings of the reader (on stderr, and in --json).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/mocap/formats/trial_file.h"
#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

void add_inspect_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto marker = std::make_shared<std::string>("BOWL");
  CLI::App* cmd = app.add_subcommand("inspect", "rate, frames, markers, gaps and the motion window of a trial file");
  cmd->add_option("file", *path, "a Vicon Nexus Trajectories CSV, a C3D or a trial JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->add_option("--window-marker", *marker, "marker whose speed defines the motion window")->capture_default_str();
  cmd->callback([path, json, marker] {
    const TrialFileRead read = read_trial_file_with_details(*path);
    const Trial& trial = read.trial;
    for (const std::string& w : read.warnings) std::fprintf(stderr, "%s: warning: %s\n", path->c_str(), w.c_str());
    nlohmann::ordered_json gaps = nlohmann::ordered_json::object();
    for (int64_t m = 0; m < trial.markers(); ++m) {
      int64_t missing = 0;
      for (int64_t f = 0; f < trial.frames; ++f) missing += trial.present(f, m) ? 0 : 1;
      gaps[trial.marker_names[static_cast<std::size_t>(m)]] = missing;
    }
    // The window is looked for on the named marker if the trial has it (after
    // mapping onto the canonical names), else on no marker at all.
    nlohmann::ordered_json window = nullptr;
    std::string window_note;
    MotionWindowOptions options;
    options.marker = *marker;
    Trial searched = trial;
    if (trial.marker_index(*marker) < 0) searched = map_to_canonical_markers(trial).trial;
    if (searched.marker_index(*marker) >= 0) {
      fill_gaps(searched);
      std::string why;
      if (const auto w = find_motion_window(searched, options, &why)) {
        window = {w->first_frame, w->last_frame};
      } else {
        window_note = why;
      }
    } else {
      window_note = "the trial has no marker " + *marker;
    }
    if (*json) {
      nlohmann::ordered_json out;
      out["file"] = *path;
      out["format"] = trial_format_name(read.format);
      out["units"] = read.units;
      out["first_frame"] = read.first_frame;
      out["rate_hz"] = trial.frame_rate_hz;
      out["frames"] = trial.frames;
      out["duration_s"] = trial.duration_s();
      out["markers"] = trial.marker_names;
      out["gaps"] = gaps;
      out["window"] = window;
      if (!window_note.empty()) out["window_note"] = window_note;
      out["warnings"] = read.warnings;
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::printf("%s\n  rate %.4g Hz, %lld frames (%.2f s), %lld markers\n", path->c_str(), trial.frame_rate_hz,
                static_cast<long long>(trial.frames), trial.duration_s(), static_cast<long long>(trial.markers()));
    std::printf("  %-12s %s\n", "marker", "missing frames");
    for (const auto& [name, missing] : gaps.items()) {
      std::printf("  %-12s %lld\n", name.c_str(), static_cast<long long>(missing.get<int64_t>()));
    }
    if (window.is_null()) {
      std::printf("  motion window: none (%s)\n", window_note.c_str());
    } else {
      std::printf("  motion window: frames %lld-%lld (marker %s)\n", static_cast<long long>(window[0].get<int64_t>()),
                  static_cast<long long>(window[1].get<int64_t>()), marker->c_str());
    }
  });
}

}  // namespace motion::lab
