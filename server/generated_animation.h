// Generate's character animation (GenerateRequest.animation): the request's
// checks and defaults, and one generated motion as the wire's Animation in
// the requested formats, all made by core/animation (the same code
// motion-lab and motionctl use).
#pragma once

#include <string>

#include "core/animation/character_animation.h"
#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"

namespace motion::server {

inline constexpr double kDefaultAnimationRateHz = 30;
inline constexpr double kMinAnimationRateHz = 24;
inline constexpr double kMaxAnimationRateHz = 240;

// Throws RequestError INVALID_ARGUMENT naming `field`.<sub-field> and the limit:
// no format, an unspecified, unknown or repeated format, a rate outside
// 24-240 Hz, an unknown root motion, a height outside 1.45-2.05 m.
void check_animation_request(const v1::AnimationRequest& request, const std::string& field);

// The request with its defaults (check_animation_request first).
CharacterAnimationOptions character_animation_options(const v1::AnimationRequest& request);

// The requested formats of `motion` (canonical markers) as an Animation.
// Throws what animate_character throws.
v1::Animation generated_animation(const Trial& motion, const v1::AnimationRequest& request);

// The skeleton animation in its wire form.
void fill_skeleton_animation(const CharacterAnimation& animation, v1::SkeletonAnimation* out);

}  // namespace motion::server
