// A trial's motion as a character animation file, chosen by the extension:
// .bvh (character_bvh.h) or .glb (character_gltf.h). The trial's markers are
// mapped onto the canonical 16 (subject prefixes stripped, an optional alias
// table; core/mocap/naming/marker_mapping.h) and animated on the humanoid rig
// (character_animation.h) with the given options.
#pragma once

#include <optional>
#include <string>

#include "core/animation/character_animation.h"
#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/trial.h"

namespace motion {

enum class CharacterFileFormat { kBvh, kGlb };

// .bvh or .glb in any case; std::nullopt for any other name.
std::optional<CharacterFileFormat> character_file_format_of(const std::string& path);
const char* character_file_format_name(CharacterFileFormat format);  // "BVH", "glTF binary"

struct CharacterFileWrite {
  CharacterFileFormat format = CharacterFileFormat::kBvh;
  MarkerMappingReport mapping;
  CharacterAnimation animation;
};

// The file's bytes in `format`.
std::string character_file_bytes(const CharacterAnimation& animation, CharacterFileFormat format);

// Writes `path` atomically. Throws std::invalid_argument for a name without
// .bvh or .glb, a trial without the canonical body markers (BOWL may be
// missing: the bowl bone then stays at rest), and what animate_character throws.
CharacterFileWrite write_character_animation_file(const std::string& path, const Trial& trial,
                                                  const CharacterAnimationOptions& options,
                                                  const MarkerAliases& aliases = {});

}  // namespace motion
