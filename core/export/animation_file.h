// A trial's motion as an animation file, chosen by the extension: .bvh
// (bvh_writer.h) or .glb (gltf_writer.h). The trial's markers are mapped
// onto the canonical 16 (subject prefixes stripped, an optional alias
// table; core/mocap/marker_mapping.h), the skeleton is fitted
// (core/mocap/skeleton.h) and its rig (animation_rig.h) written at the
// trial's frame rate.
#pragma once

#include <optional>
#include <string>

#include "core/export/animation_rig.h"
#include "core/mocap/marker_mapping.h"
#include "core/mocap/skeleton.h"
#include "core/mocap/trial.h"

namespace motion {

enum class AnimationFormat { kBvh, kGlb };

// .bvh or .glb in any case; std::nullopt for any other name.
std::optional<AnimationFormat> animation_format_of(const std::string& path);
const char* animation_format_name(AnimationFormat format);  // "BVH", "glTF binary"

struct AnimationFileWrite {
  AnimationFormat format = AnimationFormat::kBvh;
  MarkerMappingReport mapping;
  Skeleton skeleton;
  AnimationRig rig;
};

// Writes `path` atomically. Throws std::invalid_argument for a name without
// .bvh or .glb, and whatever map_to_canonical_markers and fit_skeleton throw
// (a trial without the 15 body markers).
AnimationFileWrite write_animation_file(const std::string& path, const Trial& trial, const MarkerAliases& aliases = {});

}  // namespace motion
