// The work Generate adds for a character animation of one motion, on the
// engine alone: animating a generator-sized motion (32 frames over 5.17 s,
// the length of the motion `motionctl bench --method generate` asks for) at
// 60 fps on the humanoid rig (fit, targets, resampling, foot locking, IK),
// and writing the result as glb and BVH. docs/benchmarks.md has the
// measured numbers.
//
//   build/ci/bench/motion_bench --benchmark_filter='Character'
#include <benchmark/benchmark.h>

#include "core/animation/character_animation.h"
#include "core/animation/character_bvh.h"
#include "core/animation/character_gltf.h"
#include "core/mocap/dataset/synthetic_carry.h"

namespace motion {
namespace {

// 32 frames at 31 / 5.17 Hz, the bowl moving from 0.5 s to 4.5 s: a generated motion's size.
Trial generator_sized_motion() {
  SyntheticCarryOptions o;
  o.rate_hz = 31 / 5.17;
  o.duration_s = 32 / o.rate_hz;
  o.move_start_s = 0.5;
  o.move_end_s = 4.5;
  o.bowl_end = Eigen::Vector3d(1.4, 0.2, 0.75);
  return make_synthetic_carry(o);
}

void BM_AnimateCharacter60Fps(benchmark::State& state) {
  const Trial motion = generator_sized_motion();
  for (auto _ : state) {
    CharacterAnimation a = animate_character(motion, {60, RootMotion::kWorld, 1.75});
    benchmark::DoNotOptimize(a.poses.data());
  }
  state.counters["frames"] = static_cast<double>(animate_character(motion, {60, RootMotion::kWorld, 1.75}).frames);
}
BENCHMARK(BM_AnimateCharacter60Fps)->Unit(benchmark::kMicrosecond);

void BM_WriteCharacterGlb(benchmark::State& state) {
  const CharacterAnimation a = animate_character(generator_sized_motion(), {60, RootMotion::kWorld, 1.75});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string glb = write_character_glb(a);
    bytes = glb.size();
    benchmark::DoNotOptimize(glb.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_WriteCharacterGlb)->Unit(benchmark::kMicrosecond);

void BM_WriteCharacterBvh(benchmark::State& state) {
  const CharacterAnimation a = animate_character(generator_sized_motion(), {60, RootMotion::kWorld, 1.75});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string bvh = write_character_bvh(a);
    bytes = bvh.size();
    benchmark::DoNotOptimize(bvh.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_WriteCharacterBvh)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motion
