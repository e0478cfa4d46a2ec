// Sessions: trials joined by bridges (session.h).
#include "core/sim/session.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/parallel/thread_pool.h"
#include "core/random/random.h"
#include "core/sim/tracker_session.h"

namespace motion::sim {
namespace {

using Pose = std::vector<std::optional<Eigen::Vector3d>>;  // per marker; empty: never present

// Every marker's last (or first) present sample of a trial.
Pose edge_pose(const Trial& t, bool last) {
  Pose pose(static_cast<std::size_t>(t.markers()));
  for (int64_t m = 0; m < t.markers(); ++m) {
    for (int64_t i = 0; i < t.frames; ++i) {
      const int64_t f = last ? t.frames - 1 - i : i;
      if (t.present(f, m)) {
        pose[static_cast<std::size_t>(m)] = Eigen::Vector3d(t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2));
        break;
      }
    }
  }
  return pose;
}

struct Frame2d {
  Eigen::Vector3d root;  // pelvis centre
  double heading = 0;    // angle of the pelvis' forward direction about z
};

Frame2d body_frame(const Pose& pose, const Trial& t) {
  const auto at = [&](const char* name) -> Eigen::Vector3d {
    const int64_t m = t.marker_index(name);
    const auto& p = pose.at(static_cast<std::size_t>(std::max<int64_t>(m, 0)));
    if (m < 0 || !p) throw std::invalid_argument(std::string("session bridge: marker ") + name + " is missing");
    return *p;
  };
  if (t.marker_index("LASI") < 0) {
    // A tracker's points: the root between the hip joints, forward perpendicular to them.
    const bool kinect = t.marker_index("HipLeft") >= 0;
    const Eigen::Vector3d left = at(kinect ? "HipLeft" : "left_hip"), right = at(kinect ? "HipRight" : "right_hip");
    return {0.5 * (left + right), std::atan2(left.y() - right.y(), left.x() - right.x()) - std::numbers::pi / 2};
  }
  const Eigen::Vector3d front = 0.5 * (at("LASI") + at("RASI"));
  const Eigen::Vector3d back = 0.5 * (at("LPSI") + at("RPSI"));
  return {0.5 * (front + back), std::atan2(front.y() - back.y(), front.x() - back.x())};
}

Eigen::Vector3d rotate_z(const Eigen::Vector3d& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z()};
}

double smoothstep(double u) { return u * u * (3 - 2 * u); }

// Turns every marker of `t` by `angle` about the vertical through `pivot`.
void rotate_about_vertical(Trial& t, const Eigen::Vector3d& pivot, double angle) {
  for (int64_t f = 0; f < t.frames; ++f)
    for (int64_t m = 0; m < t.markers(); ++m) {
      const Eigen::Vector3d p(t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2));
      const Eigen::Vector3d q = pivot + rotate_z(p - pivot, angle);
      t.at(f, m, 0) = q.x();
      t.at(f, m, 1) = q.y();
    }
}

// The bowl's travel in the horizontal plane from the trial's first to its last sample, if both exist.
std::optional<Eigen::Vector3d> bowl_travel(const Trial& t, int64_t bowl) {
  const std::optional<Eigen::Vector3d> from = edge_pose(t, false)[static_cast<std::size_t>(bowl)];
  const std::optional<Eigen::Vector3d> to = edge_pose(t, true)[static_cast<std::size_t>(bowl)];
  if (!from || !to) return std::nullopt;
  Eigen::Vector3d d = *to - *from;
  d.z() = 0;
  return d.norm() > 1e-6 ? std::optional(d) : std::nullopt;
}

void translate_xy(Trial& t, const Eigen::Vector3d& shift) {
  for (int64_t f = 0; f < t.frames; ++f)
    for (int64_t m = 0; m < t.markers(); ++m) {
      t.at(f, m, 0) += shift.x();
      t.at(f, m, 1) += shift.y();
    }
}

// The bridge between pose a (end of a trial) and pose b (start of the next). With ease_bowl the bowl moves
// from a's to b's position over the bridge, else it keeps a's x and y.
Trial bridge(const Trial& like, const Pose& a, const Pose& b, const TrialPlacement& length, bool ease_bowl,
             const SessionOptions& options, RandomStream& rng) {
  const int64_t frames = length.idle_before + length.walk + length.idle_after;
  Trial out = Trial::empty(like.marker_names, frames, like.frame_rate_hz);
  const Frame2d fa = body_frame(a, like), fb = body_frame(b, like);
  double turn = fb.heading - fa.heading;
  turn = std::remainder(turn, 2 * std::numbers::pi);
  // The root's curve reaches walk_back_m behind the body halfway (a quadratic Bezier).
  const Eigen::Vector3d back = -rotate_z(Eigen::Vector3d(1, 0, 0), fa.heading) * options.walk_back_m;
  const Eigen::Vector3d control = 0.5 * (fa.root + fb.root) + 2 * back;
  const int64_t bowl = like.marker_index("BOWL");
  for (int64_t f = 0; f < frames; ++f) {
    const double u = smoothstep(
        std::clamp(static_cast<double>(f - length.idle_before) / static_cast<double>(length.walk), 0.0, 1.0));
    const Eigen::Vector3d root = (1 - u) * (1 - u) * fa.root + 2 * u * (1 - u) * control + u * u * fb.root;
    const double heading = fa.heading + u * turn;
    for (int64_t m = 0; m < like.markers(); ++m) {
      const auto& pa = a[static_cast<std::size_t>(m)];
      const auto& pb = b[static_cast<std::size_t>(m)];
      if (!pa || !pb) continue;  // a marker missing from a trial stays a gap
      Eigen::Vector3d p;
      if (m == bowl) {
        const double v = smoothstep(static_cast<double>(f + 1) / static_cast<double>(frames + 1));
        p = ease_bowl ? Eigen::Vector3d((1 - v) * *pa + v * *pb)
                      : Eigen::Vector3d(pa->x(), pa->y(), (1 - v) * pa->z() + v * pb->z());
      } else {
        const Eigen::Vector3d la = rotate_z(*pa - fa.root, -fa.heading);
        const Eigen::Vector3d lb = rotate_z(*pb - fb.root, -fb.heading);
        p = root + rotate_z((1 - u) * la + u * lb, heading);
      }
      for (int axis = 0; axis < 3; ++axis) out.at(f, m, axis) = p[axis] + rng.normal(0, options.noise_m);
    }
  }
  return out;
}

// Turns and moves a trial as its placement says.
void place(Trial& t, const TrialPlacement& p) {
  if (p.turn != 0) rotate_about_vertical(t, p.pivot, p.turn);
  translate_xy(t, p.shift);
}

void append(Trial& to, const Trial& t) {
  to.positions.insert(to.positions.end(), t.positions.begin(), t.positions.end());
  to.frames += t.frames;
}

}  // namespace

Session join_trials(const std::vector<Trial>& trials, const SessionOptions& options) {
  if (trials.empty()) throw std::invalid_argument("join_trials: no trials");
  Session s;
  s.recording = Trial::empty(trials[0].marker_names, 0, trials[0].frame_rate_hz);
  const double rate = trials[0].frame_rate_hz;
  const int64_t bowl = trials[0].marker_index("BOWL");
  if (bowl < 0) throw std::invalid_argument("join_trials: no BOWL marker");
  RandomStream rng(options.seed);
  std::optional<Pose> previous_end;
  std::optional<Eigen::Vector3d> previous_travel;
  const auto frames_of = [rate](double seconds) { return std::max<int64_t>(1, std::llround(seconds * rate)); };
  for (const Trial& original : trials) {
    if (original.frame_rate_hz != rate || original.marker_names != trials[0].marker_names)
      throw std::invalid_argument("join_trials: trial '" + original.id + "' has another rate or other markers");
    Trial t = original;
    TrialPlacement placed;
    if (previous_end) {
      // The trial carries the bowl back the way the previous one came (turned about the vertical through
      // its bowl's first sample), from where the previous one left it: the carries go to and fro between
      // two places instead of drifting away across the lab.
      const std::optional<Eigen::Vector3d> to = edge_pose(t, false)[static_cast<std::size_t>(bowl)];
      const std::optional<Eigen::Vector3d> travel = bowl_travel(t, bowl);
      if (to && travel && previous_travel) {
        const double back = std::atan2(-previous_travel->y(), -previous_travel->x());
        placed.turn = back - std::atan2(travel->y(), travel->x());
        placed.pivot = *to;
        rotate_about_vertical(t, *to, placed.turn);
      }
      const auto& from = (*previous_end)[static_cast<std::size_t>(bowl)];
      if (from && to) {
        placed.shift = *from - *to;
        translate_xy(t, placed.shift);
      }
      placed.idle_before = frames_of(rng.uniform(options.idle_before_min_s, options.idle_before_max_s));
      placed.walk = frames_of(options.walk_s);
      placed.idle_after = frames_of(rng.uniform(options.idle_after_min_s, options.idle_after_max_s));
      append(s.recording, bridge(t, *previous_end, edge_pose(t, false), placed, false, options, rng));
    }
    s.placements.push_back(placed);
    const int64_t offset = s.recording.frames;
    if (const std::optional<MotionWindow> w = find_motion_window(t)) {
      SessionCarry c{t.id, t.labels, offset + w->first_frame, offset + w->last_frame, 0, 0};
      c.start_s = static_cast<double>(c.first_frame) / rate;
      c.end_s = static_cast<double>(c.last_frame) / rate;
      s.carries.push_back(std::move(c));
    }
    append(s.recording, t);
    previous_end = edge_pose(t, true);
    previous_travel = bowl_travel(t, bowl);
  }
  return s;
}

Trial join_like(const std::vector<Trial>& trials, const Session& like, const SessionOptions& options) {
  if (trials.empty() || trials.size() != like.placements.size())
    throw std::invalid_argument("join_like: " + std::to_string(trials.size()) + " trials for " +
                                std::to_string(like.placements.size()) + " placements");
  Trial out = Trial::empty(trials[0].marker_names, 0, trials[0].frame_rate_hz);
  SessionOptions quiet = options;
  quiet.noise_m = 0;
  RandomStream rng(options.seed);
  std::optional<Pose> previous_end;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].frame_rate_hz != out.frame_rate_hz || trials[i].marker_names != out.marker_names)
      throw std::invalid_argument("join_like: trial '" + trials[i].id + "' has another rate or other markers");
    Trial t = trials[i];
    place(t, like.placements[i]);
    if (previous_end) append(out, bridge(t, *previous_end, edge_pose(t, false), like.placements[i], true, quiet, rng));
    append(out, t);
    previous_end = edge_pose(t, true);
  }
  if (out.frames != like.recording.frames)
    throw std::invalid_argument("join_like: " + std::to_string(out.frames) + " frames, the session has " +
                                std::to_string(like.recording.frames));
  return out;
}

Session simulate_session(const CorpusPlan& plan, int participant, const SessionOptions& options) {
  if (plan.config.tracker.point_set != PointSet::kMarkers) return simulate_tracker_session(plan, participant, options);
  std::vector<Trial> trials;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    if (plan.trials[i].participant != participant) continue;
    if (options.trials_per_session > 0 && trials.size() >= options.trials_per_session) break;
    trials.push_back(simulate_corpus_trial(plan, i));
  }
  if (trials.empty())
    throw std::invalid_argument("simulate_session: participant " + std::to_string(participant) + " has no trials");
  SessionOptions o = options;
  o.seed = options.seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(participant + 1));
  Session s = join_trials(trials, o);
  s.recording.id = plan.participants.at(static_cast<std::size_t>(participant)).id + "_session";
  return s;
}

namespace {

std::string carries_csv(const Session& s) {
  std::ostringstream out;
  out << "carry,trial_id,start_s,end_s,first_frame,last_frame,participant,size,weight,balance,orientation,strategy\n";
  out << std::fixed << std::setprecision(4);
  for (std::size_t i = 0; i < s.carries.size(); ++i) {
    const SessionCarry& c = s.carries[i];
    const TrialLabels& l = c.labels;
    out << i << ',' << c.trial_id << ',' << c.start_s << ',' << c.end_s << ',' << c.first_frame << ',' << c.last_frame
        << ',' << l.participant << ',' << l.size << ',' << l.weight << ',' << l.balance << ',' << l.orientation << ','
        << l.strategy << '\n';
  }
  return out.str();
}

}  // namespace

void write_sessions(const std::string& dir, const SimulatorConfig& config, const SessionOptions& options,
                    const CorpusProgress& progress) {
  const CorpusPlan plan = plan_corpus(config);
  std::filesystem::create_directories(dir);
  const std::size_t total = plan.participants.size();
  std::mutex mutex;
  std::size_t done = 0;
  // One participant per worker; each session is written as soon as it is simulated.
  parallel_for(static_cast<int64_t>(total), 1, [&](int64_t begin, int64_t end) {
    for (int64_t p = begin; p < end; ++p) {
      const Session s = simulate_session(plan, static_cast<int>(p), options);
      const std::filesystem::path base = std::filesystem::path(dir) / s.recording.id;
      ViconCsvWriteOptions csv;
      csv.subject = plan.participants[static_cast<std::size_t>(p)].id;
      csv.decimals = config.csv_decimals;
      write_vicon_csv_file(base.string() + ".csv", s.recording, csv);
      write_file_atomically(base.string() + ".carries.csv", carries_csv(s));
      std::lock_guard lock(mutex);
      ++done;
      if (progress) progress(done, total);
    }
  });
}

}  // namespace motion::sim
