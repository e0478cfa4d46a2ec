#include "core/animation/character_animation_file.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/animation/character_bvh.h"
#include "core/animation/character_gltf.h"
#include "core/io/atomic_file.h"

namespace motion {
namespace {

bool ends_with_ignoring_case(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), s.end() - static_cast<std::ptrdiff_t>(suffix.size()),
                    [](char lower, char c) { return std::tolower(static_cast<unsigned char>(c)) == lower; });
}

void require_body_markers(const MarkerMappingReport& mapping) {
  std::string missing;
  for (const std::string& name : mapping.missing)
    if (name != "BOWL") missing += (missing.empty() ? "" : " ") + name;
  if (!missing.empty()) {
    throw std::invalid_argument("character animation: the rig needs the body markers, and the trial has no " + missing +
                                " (map lab names onto them with an alias file)");
  }
}

}  // namespace

std::optional<CharacterFileFormat> character_file_format_of(const std::string& path) {
  if (ends_with_ignoring_case(path, ".bvh")) return CharacterFileFormat::kBvh;
  if (ends_with_ignoring_case(path, ".glb")) return CharacterFileFormat::kGlb;
  return std::nullopt;
}

const char* character_file_format_name(CharacterFileFormat format) {
  return format == CharacterFileFormat::kBvh ? "BVH" : "glTF binary";
}

std::string character_file_bytes(const CharacterAnimation& animation, CharacterFileFormat format) {
  return format == CharacterFileFormat::kBvh ? write_character_bvh(animation) : write_character_glb(animation);
}

CharacterFileWrite write_character_animation_file(const std::string& path, const Trial& trial,
                                                  const CharacterAnimationOptions& options,
                                                  const MarkerAliases& aliases) {
  const std::optional<CharacterFileFormat> format = character_file_format_of(path);
  if (!format) throw std::invalid_argument("character animation: '" + path + "' is neither .bvh nor .glb");
  MappedTrial mapped = map_to_canonical_markers(trial, aliases);
  CharacterFileWrite out;
  out.format = *format;
  out.mapping = std::move(mapped.report);
  require_body_markers(out.mapping);
  out.animation = animate_character(mapped.trial, options);
  write_file_atomically(path, character_file_bytes(out.animation, out.format));
  return out;
}

}  // namespace motion
