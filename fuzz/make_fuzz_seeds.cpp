// Writes the generated seed corpora of the fuzz harnesses (scripts/fuzz.sh
// adds the real files of ../shared/data): small valid inputs of every format,
// from the synthetic carry, so mutations start from the structure.
//   make_fuzz_seeds OUT_DIR    -> OUT_DIR/<harness>/<seed>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "core/classify/classifier_model.h"
#include "core/io/checkpoint.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/point_sets.h"
#include "server/convert.h"

namespace fs = std::filesystem;
using namespace motion;

namespace {

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

Trial carry(double seconds, double rate_hz, uint64_t seed) {
  SyntheticCarryOptions o;
  o.duration_s = seconds;
  o.rate_hz = rate_hz;
  o.seed = seed;
  return make_synthetic_carry(o);
}

void classify_seeds(const fs::path& dir) {
  v1::ClassifyRequest raw;
  *raw.add_sequences() = server::to_sequence(carry(2.5, 60, 1));
  put(dir, "raw.pb", raw.SerializeAsString());
  const ClassificationPreprocessing preprocessing;
  v1::ClassifyRequest window;
  window.set_input_kind(v1::INPUT_KIND_SAMPLED_WINDOW);
  *window.add_sequences() = server::to_sequence(prepare_for_classification(carry(2.5, 60, 2), preprocessing).sampled);
  put(dir, "window.pb", window.SerializeAsString());
  v1::ClassifyRequest gaps = raw;
  for (int i = 300; i < 900; ++i) gaps.mutable_sequences(0)->set_positions(i, NAN);
  (*gaps.mutable_marker_aliases())["RFIN"] = "RHND";
  put(dir, "gaps.pb", gaps.SerializeAsString());
}

// The canonical marker a tracker's point is drawn from in the seeds: the same body part and side.
std::string marker_for(const std::string& point) {
  if (point == "BOWL") return "BOWL";
  const bool right = point.find("Right") != std::string::npos || point.find("right") != std::string::npos;
  const std::string side = right ? "R" : "L";
  for (const auto& [part, marker] : {std::pair{"houlder", "SHO"},
                                     {"Elbow", "HND"},
                                     {"elbow", "HND"},
                                     {"Wrist", "HND"},
                                     {"wrist", "HND"},
                                     {"Hand", "HND"},
                                     {"Thumb", "HND"},
                                     {"thumb", "HND"},
                                     {"pinky", "HND"},
                                     {"index", "HND"},
                                     {"Hip", "ASI"},
                                     {"hip", "ASI"},
                                     {"Knee", "ASI"},
                                     {"knee", "ASI"},
                                     {"Spine", "ASI"},
                                     {"Foot", "TOE"},
                                     {"foot", "TOE"},
                                     {"Ankle", "TOE"},
                                     {"ankle", "TOE"},
                                     {"heel", "TOE"}})
    if (point.find(part) != std::string::npos) return side + marker;
  return side + "FHD";  // the head's points
}

// The synthetic carry at 30 Hz as a tracker's points (each at its body part's marker), with jittered frame times.
Trial tracker_trial(PointSet set, int64_t frames) {
  const Trial markers = carry(static_cast<double>(frames) / 30.0, 30, 8);
  Trial t = Trial::empty(point_set_names(set), markers.frames, 30);
  t.id = "tracker";
  for (int64_t m = 0; m < t.markers(); ++m) {
    const int64_t source = markers.required_marker_index(marker_for(t.marker_names[static_cast<std::size_t>(m)]));
    for (int64_t f = 0; f < t.frames; ++f)
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = markers.at(f, source, a);
  }
  for (int64_t f = 0; f < t.frames; ++f)
    t.timestamps_s.push_back(static_cast<double>(f) / 30.0 + 0.002 * static_cast<double>((f * 7) % 5 - 2));
  return t;
}

v1::Sequence tracker_sequence(const Trial& t, PointSet set, bool timed) {
  v1::Sequence s = server::to_sequence(t);
  s.set_point_set(to_string(set));
  if (timed)
    for (const double time : t.timestamps_s) s.add_timestamps_s(time);
  return s;
}

// Point sets (every set's names, none, an unknown joint, no BOWL, aliases) and timestamps_s (good,
// repeated, NaN, too few, not one per frame) for Classify.
void point_set_seeds(const fs::path& dir) {
  const Trial kinect = tracker_trial(PointSet::kKinectV2, 90), mediapipe = tracker_trial(PointSet::kMediaPipePose, 60);
  const auto one = [&](const std::string& name, const v1::Sequence& s, const MarkerAliases& aliases = {}) {
    v1::ClassifyRequest r;
    *r.add_sequences() = s;
    for (const auto& [from, to] : aliases) (*r.mutable_marker_aliases())[from] = to;
    put(dir, name, r.SerializeAsString());
  };
  one("kinect.pb", tracker_sequence(kinect, PointSet::kKinectV2, false));
  v1::Sequence unnamed = tracker_sequence(mediapipe, PointSet::kMediaPipePose, false);
  unnamed.clear_marker_names();
  one("mediapipe-unnamed.pb", unnamed);
  v1::Sequence unknown = tracker_sequence(kinect, PointSet::kKinectV2, false);
  unknown.set_marker_names(3, "Skull");
  one("unknown-joint.pb", unknown);
  v1::Sequence aliased = tracker_sequence(kinect, PointSet::kKinectV2, false);
  aliased.set_marker_names(aliased.marker_names_size() - 1, "object");
  one("aliases.pb", aliased, {{"object", "BOWL"}});
  one("no-bowl.pb", aliased);
  const v1::Sequence timed = tracker_sequence(kinect, PointSet::kKinectV2, true);
  one("timed.pb", timed);
  v1::Sequence repeated = timed, nan = timed, few = timed, markers_timed = server::to_sequence(carry(1.5, 60, 6));
  repeated.set_timestamps_s(10, repeated.timestamps_s(9));
  nan.set_timestamps_s(20, NAN);
  few.mutable_timestamps_s()->Truncate(1);
  for (int i = 0; i < 89; ++i) markers_timed.add_timestamps_s(i / 60.0 + 0.003 * (i % 3));  // one time short
  one("timed-repeated.pb", repeated);
  one("timed-nan.pb", nan);
  one("timed-one-time.pb", few);
  one("timed-count-mismatch.pb", markers_timed);
}

// ClassifyStream chunks: the request's sequences in order (the first names the points).
void stream_seeds(const fs::path& dir) {
  const Trial kinect = tracker_trial(PointSet::kKinectV2, 120), markers = carry(2.0, 60, 7);
  const auto chunks = [&](const std::string& name, const v1::Sequence& whole, int count) {
    v1::ClassifyRequest r;
    const int frames = static_cast<int>(whole.frames()), width = whole.positions_size() / std::max(1, frames);
    for (int c = 0; c < count; ++c) {
      const int first = frames * c / count, last = frames * (c + 1) / count;
      v1::Sequence& s = *r.add_sequences();
      if (c == 0) {
        s = whole;
        s.clear_positions();
        s.clear_timestamps_s();
      }
      s.set_frames(static_cast<uint32_t>(last - first));
      for (int i = first * width; i < last * width; ++i) s.add_positions(whole.positions(i));
      for (int f = first; f < last && whole.timestamps_s_size() > 0; ++f) s.add_timestamps_s(whole.timestamps_s(f));
    }
    put(dir, name, r.SerializeAsString());
  };
  chunks("kinect-timed.pb", tracker_sequence(kinect, PointSet::kKinectV2, true), 4);
  chunks("kinect.pb", tracker_sequence(kinect, PointSet::kKinectV2, false), 3);
  chunks("markers.pb", server::to_sequence(markers), 5);
  v1::Sequence backwards = tracker_sequence(kinect, PointSet::kKinectV2, true);
  backwards.set_timestamps_s(61, backwards.timestamps_s(40));
  chunks("kinect-time-back-across-chunks.pb", backwards, 2);
}

void checkpoint_seeds(const fs::path& whole, const fs::path& resealed) {
  Checkpoint tiny;
  tiny.metadata["model.kind"] = "classifier";
  tiny.metadata["classifier.task"] = "balance";
  tiny.tensors.emplace_back("w", TensorF::full({2, 3}, 0.5f));
  ClassifierModel model(Task::kBalance, ClassifierArchitecture::kHierarchical, 3);
  model.normalization =
      FeatureNormalization::fit({prepare_for_classification(carry(2.5, 60, 3), model.preprocessing).features,
                                 prepare_for_classification(carry(2.5, 60, 4), model.preprocessing).features});
  for (const auto& [name, c] : {std::pair{"tiny.ckpt", tiny}, std::pair{"classifier.ckpt", model.to_checkpoint()}}) {
    const std::string bytes = serialize_checkpoint(c);
    put(whole, name, bytes);
    put(resealed, name, bytes.substr(0, bytes.size() - 4));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  const Trial short_carry = carry(1.0, 30, 5);
  std::ostringstream csv;
  write_vicon_csv(csv, short_carry);
  put(out / "vicon_csv", "carry.csv", csv.str());
  put(out / "c3d", "carry.c3d", write_c3d(short_carry));
  put(out / "trial_json", "carry.json", write_trial_json(short_carry));
  put(out / "marker_aliases", "aliases.csv", "# lab,canonical\nP07:RFIN,RHND\nLFIN , LHND\n\xEF\xBB\xBFX,BOWL\n");
  classify_seeds(out / "classify_request");
  point_set_seeds(out / "classify_request");
  stream_seeds(out / "stream_chunks");
  std::ostringstream timed_csv;
  write_vicon_csv(timed_csv, tracker_trial(PointSet::kKinectV2, 20));
  put(out / "vicon_csv", "timed.csv", timed_csv.str());
  checkpoint_seeds(out / "checkpoint", out / "checkpoint_resealed");
  std::cout << "seeds written under " << out << "\n";
  return 0;
}
