#include "server/generated_animation.h"

#include <cmath>
#include <set>

#include "core/animation/character_bvh.h"
#include "core/animation/character_gltf.h"
#include "server/client_text.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

void check_formats(const v1::AnimationRequest& request, const std::string& field) {
  if (request.formats_size() == 0) {
    throw invalid_argument(field + ".formats: at least one of ANIMATION_FORMAT_SKELETON, _BVH, _GLB");
  }
  std::set<int> seen;
  for (int i = 0; i < request.formats_size(); ++i) {
    const int f = request.formats(i);
    const std::string at = field + ".formats[" + std::to_string(i) + "]";
    if (f == v1::ANIMATION_FORMAT_UNSPECIFIED || !v1::AnimationFormat_IsValid(f)) {
      throw invalid_argument(at + ": must be ANIMATION_FORMAT_SKELETON, _BVH or _GLB (got " + std::to_string(f) + ")");
    }
    if (!seen.insert(f).second) throw invalid_argument(at + ": " + v1::AnimationFormat_Name(f) + " is repeated");
  }
}

}  // namespace

void check_animation_request(const v1::AnimationRequest& request, const std::string& field) {
  check_formats(request, field);
  if (request.has_frame_rate_hz()) {
    const double r = request.frame_rate_hz();
    if (!std::isfinite(r) || r < kMinAnimationRateHz || r > kMaxAnimationRateHz) {
      throw invalid_argument(field + ".frame_rate_hz: must be in [24, 240] Hz (got " + number_text(r) + ")");
    }
  }
  if (!v1::RootMotion_IsValid(request.root_motion())) {
    throw invalid_argument(field + ".root_motion: must be ROOT_MOTION_WORLD or ROOT_MOTION_IN_PLACE (got " +
                           std::to_string(request.root_motion()) + ")");
  }
  if (request.has_body_height_m()) {
    const double h = request.body_height_m();
    if (!std::isfinite(h) || h < kMinBodyHeightM || h > kMaxBodyHeightM) {
      throw invalid_argument(field + ".body_height_m: must be in [1.45, 2.05] m (got " + number_text(h) + ")");
    }
  }
}

CharacterAnimationOptions character_animation_options(const v1::AnimationRequest& request) {
  CharacterAnimationOptions o;
  o.frame_rate_hz = request.has_frame_rate_hz() ? request.frame_rate_hz() : kDefaultAnimationRateHz;
  o.root_motion = request.root_motion() == v1::ROOT_MOTION_IN_PLACE ? RootMotion::kInPlace : RootMotion::kWorld;
  o.body_height_m = request.has_body_height_m() ? request.body_height_m() : kDefaultBodyHeightM;
  return o;
}

void fill_skeleton_animation(const CharacterAnimation& a, v1::SkeletonAnimation* out) {
  for (const RigBone& b : a.rig.bones) {
    v1::RigBone* bone = out->add_bones();
    bone->set_name(b.name);
    bone->set_parent(b.parent);
    for (int i = 0; i < 3; ++i) bone->add_rest_offset(b.rest_offset[i]);
    for (int i = 0; i < 3; ++i) bone->add_end_offset(b.end_offset[i]);
    bone->set_translates(b.translates);
  }
  out->set_frame_rate_hz(a.frame_rate_hz);
  out->set_frames(static_cast<uint32_t>(a.frames));
  out->set_body_height_m(a.rig.body_height_m);
  out->set_root_motion(a.root_motion == RootMotion::kInPlace ? v1::ROOT_MOTION_IN_PLACE : v1::ROOT_MOTION_WORLD);
  const auto add3 = [](google::protobuf::RepeatedField<float>* to, const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) to->Add(static_cast<float>(v[i]));
  };
  out->mutable_rotations()->Reserve(static_cast<int>(a.frames) * kHumanoidBoneCount * 4);
  for (const CharacterPose& pose : a.poses) {
    add3(out->mutable_root_translations(), pose.translation[bone_index(HumanoidBone::kRoot)]);
    add3(out->mutable_hips_translations(), pose.translation[bone_index(HumanoidBone::kHips)]);
    add3(out->mutable_bowl_translations(), pose.translation[bone_index(HumanoidBone::kBowl)]);
    for (const Eigen::Quaterniond& q : pose.rotation) {
      const Eigen::Quaterniond u = q.normalized();
      for (const double c : {u.x(), u.y(), u.z(), u.w()}) out->add_rotations(static_cast<float>(c));
    }
  }
}

v1::Animation generated_animation(const Trial& motion, const v1::AnimationRequest& request) {
  const CharacterAnimation a = animate_character(motion, character_animation_options(request));
  v1::Animation out;
  for (const int format : request.formats()) {
    if (format == v1::ANIMATION_FORMAT_SKELETON) fill_skeleton_animation(a, out.mutable_skeleton());
    if (format == v1::ANIMATION_FORMAT_BVH) out.set_bvh(write_character_bvh(a));
    if (format == v1::ANIMATION_FORMAT_GLB) out.set_glb(write_character_glb(a));
  }
  return out;
}

}  // namespace motion::server
