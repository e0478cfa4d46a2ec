#include "core/export/animation_file.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/export/bvh_writer.h"
#include "core/export/gltf_writer.h"

namespace motion {
namespace {

bool ends_with_ignoring_case(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), s.end() - static_cast<std::ptrdiff_t>(suffix.size()),
                    [](char lower, char c) { return std::tolower(static_cast<unsigned char>(c)) == lower; });
}

// The canonical body markers (all but BOWL) without a source marker.
void require_body_markers(const MarkerMappingReport& mapping) {
  std::string missing;
  for (const std::string& name : mapping.missing)
    if (name != "BOWL") missing += (missing.empty() ? "" : " ") + name;
  if (!missing.empty()) {
    throw std::invalid_argument("animation export: the skeleton needs the body markers, and the trial has no " +
                                missing + " (map lab names onto them with an alias file)");
  }
}

}  // namespace

std::optional<AnimationFormat> animation_format_of(const std::string& path) {
  if (ends_with_ignoring_case(path, ".bvh")) return AnimationFormat::kBvh;
  if (ends_with_ignoring_case(path, ".glb")) return AnimationFormat::kGlb;
  return std::nullopt;
}

const char* animation_format_name(AnimationFormat format) {
  return format == AnimationFormat::kBvh ? "BVH" : "glTF binary";
}

AnimationFileWrite write_animation_file(const std::string& path, const Trial& trial, const MarkerAliases& aliases) {
  const std::optional<AnimationFormat> format = animation_format_of(path);
  if (!format) throw std::invalid_argument("animation export: '" + path + "' is neither .bvh nor .glb");
  MappedTrial mapped = map_to_canonical_markers(trial, aliases);
  AnimationFileWrite out;
  out.format = *format;
  out.mapping = std::move(mapped.report);
  require_body_markers(out.mapping);
  out.skeleton = fit_skeleton(mapped.trial);
  out.rig = make_animation_rig(out.skeleton, mapped.trial.frame_rate_hz);
  if (out.format == AnimationFormat::kBvh) {
    write_bvh_file(path, out.rig);
  } else {
    write_glb_file(path, out.rig);
  }
  return out;
}

}  // namespace motion
