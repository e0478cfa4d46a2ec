#include "core/animation/body_targets.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "core/animation/natural_cubic_spline.h"
#include "core/animation/rotation_track.h"

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Matrix3d rig_from_trial_matrix() {
  Matrix3d c;
  c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return c;
}

// A segment frame's rest orientation in the rig: forward on +Z, left on +X, up on +Y.
Matrix3d segment_rest_axes() {
  Matrix3d r;
  r << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return r;
}

Quaterniond segment_orientation(const Matrix3d& segment) {
  return Quaterniond(Matrix3d(rig_from_trial_matrix() * segment * segment_rest_axes().transpose())).normalized();
}

bool fitted(const Skeleton& s, std::size_t f) {
  for (const auto& j : s.joints[f])
    if (!j.allFinite()) return false;
  return s.segments[f].pelvis.allFinite() && s.segments[f].thorax.allFinite() && s.segments[f].head.allFinite();
}

// For every frame the nearest frame where `ok` holds (the earlier on a tie); empty when there is none.
std::vector<std::size_t> nearest_where(std::size_t n, const std::function<bool(std::size_t)>& ok) {
  std::vector<std::size_t> nearest(n, n);
  for (std::size_t f = 0, last = n; f < n; ++f) {
    if (ok(f)) last = f;
    nearest[f] = last;
  }
  for (std::size_t f = n, next = n; f-- > 0;) {
    if (ok(f)) next = f;
    if (next < n && (nearest[f] == n || next - f < f - nearest[f])) nearest[f] = next;
  }
  if (n == 0 || nearest[0] == n) return {};
  return nearest;
}

Vector3d marker(const Trial& t, std::size_t f, int64_t m) {
  const auto frame = static_cast<int64_t>(f);
  return {t.at(frame, m, 0), t.at(frame, m, 1), t.at(frame, m, 2)};
}

struct Scaling {
  Vector3d origin;  // rig axes, on the floor
  double scale;
  Vector3d operator()(const Vector3d& trial_point) const {
    return origin + scale * (rig_axes_from_trial(trial_point) - origin);
  }
};

BodyTargets frame_targets(const Skeleton& s, const Trial& t, std::size_t f, std::size_t bowl_frame,
                          const Scaling& to_rig) {
  const auto& j = s.joints[f];
  const auto at = [&](Joint joint) { return to_rig(j[static_cast<std::size_t>(joint)]); };
  BodyTargets b;
  b.hip_centre = 0.5 * (at(Joint::kLeftHip) + at(Joint::kRightHip));
  b.pelvis = segment_orientation(s.segments[f].pelvis);
  b.thorax = segment_orientation(s.segments[f].thorax);
  b.head = segment_orientation(s.segments[f].head);
  b.shoulder = {at(Joint::kLeftShoulder), at(Joint::kRightShoulder)};
  b.elbow = {at(Joint::kLeftElbow), at(Joint::kRightElbow)};
  b.knee = {at(Joint::kLeftKnee), at(Joint::kRightKnee)};
  b.hand = {to_rig(marker(t, f, t.required_marker_index("LHND"))),
            to_rig(marker(t, f, t.required_marker_index("RHND")))};
  b.toe = {to_rig(marker(t, f, t.required_marker_index("LTOE"))),
           to_rig(marker(t, f, t.required_marker_index("RTOE")))};
  const int64_t bowl = t.marker_index("BOWL");
  b.bowl = bowl < 0 || bowl_frame >= s.joints.size() ? b.hip_centre : to_rig(marker(t, bowl_frame, bowl));
  return b;
}

}  // namespace

Vector3d rig_axes_from_trial(const Vector3d& p) { return {p.x(), p.z(), -p.y()}; }

BodyTargetTrack body_targets(const Skeleton& s, const Trial& t, double rig_leg_length_m) {
  const std::size_t n = s.joints.size();
  const std::vector<std::size_t> body = nearest_where(n, [&](std::size_t f) { return fitted(s, f); });
  if (body.empty()) throw std::invalid_argument("character animation: the skeleton has no fitted frame");
  const int64_t bowl_marker = t.marker_index("BOWL");
  std::vector<std::size_t> bowl;
  if (bowl_marker >= 0)
    bowl = nearest_where(n, [&](std::size_t f) { return t.present(static_cast<int64_t>(f), bowl_marker); });
  const double skeleton_leg = 0.5 * (s.lengths.thigh[0] + s.lengths.shank[0] + s.lengths.thigh[1] + s.lengths.shank[1]);
  if (!(skeleton_leg > 0)) throw std::invalid_argument("character animation: the skeleton has no leg length");
  const auto& first = s.joints[body[0]];
  Vector3d origin = bowl.empty() ? rig_axes_from_trial(0.5 * (first[static_cast<std::size_t>(Joint::kLeftHip)] +
                                                              first[static_cast<std::size_t>(Joint::kRightHip)]))
                                 : rig_axes_from_trial(marker(t, bowl[0], bowl_marker));
  origin.y() = 0;
  const Scaling to_rig{origin, rig_leg_length_m / skeleton_leg};
  BodyTargetTrack track;
  track.frame_rate_hz = t.frame_rate_hz;
  track.scale = to_rig.scale;
  track.has_bowl = !bowl.empty();
  for (std::size_t f = 0; f < n; ++f)
    track.frames.push_back(frame_targets(s, t, body[f], bowl.empty() ? n : bowl[f], to_rig));
  return track;
}

int64_t resampled_frame_count(const BodyTargetTrack& track, double frame_rate_hz) {
  const double span = static_cast<double>(track.frames.size() - 1) / track.frame_rate_hz;
  return static_cast<int64_t>(std::floor(span * frame_rate_hz + 1e-9)) + 1;
}

std::vector<BodyTargets> resample_body_targets(const BodyTargetTrack& track, double frame_rate_hz, int64_t frames) {
  const double step = 1.0 / track.frame_rate_hz;
  std::vector<BodyTargets> out(static_cast<std::size_t>(frames));
  std::vector<double> samples(track.frames.size());
  // `field` picks one member of a BodyTargets (const or not).
  const auto resample_position = [&](auto field) {
    for (int a = 0; a < 3; ++a) {
      for (std::size_t f = 0; f < samples.size(); ++f) samples[f] = field(track.frames[f])[a];
      const NaturalCubicSpline spline(samples, step);
      for (std::size_t k = 0; k < out.size(); ++k) field(out[k])[a] = spline(static_cast<double>(k) / frame_rate_hz);
    }
  };
  const auto resample_rotation = [&](auto field) {
    std::vector<Quaterniond> keys;
    keys.reserve(track.frames.size());
    for (const BodyTargets& b : track.frames) keys.push_back(field(b));
    const RotationTrack rotation(std::move(keys), step);
    for (std::size_t k = 0; k < out.size(); ++k) field(out[k]) = rotation(static_cast<double>(k) / frame_rate_hz);
  };
  resample_position([](auto& b) -> auto& { return b.hip_centre; });
  resample_position([](auto& b) -> auto& { return b.bowl; });
  for (std::size_t side = 0; side < 2; ++side) {
    resample_position([side](auto& b) -> auto& { return b.shoulder[side]; });
    resample_position([side](auto& b) -> auto& { return b.elbow[side]; });
    resample_position([side](auto& b) -> auto& { return b.hand[side]; });
    resample_position([side](auto& b) -> auto& { return b.knee[side]; });
    resample_position([side](auto& b) -> auto& { return b.toe[side]; });
  }
  resample_rotation([](auto& b) -> auto& { return b.pelvis; });
  resample_rotation([](auto& b) -> auto& { return b.thorax; });
  resample_rotation([](auto& b) -> auto& { return b.head; });
  return out;
}

}  // namespace motion
