// In-process tests of Generate's character animations: every format for
// every motion, the requested rate, height and root motion, the same rig
// for every clip, and bad animation requests refused with INVALID_ARGUMENT
// naming the field and the limit, before any work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/animation/humanoid_rig.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "server/generated_animation.h"
#include "server/request_cost.h"
#include "server/server.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Synthetic carries (core/mocap/dataset/synthetic_carry.h) of 2 s at 100 Hz with the bowl moving from 0.5 s.
class CarryGenerator : public GeneratorBackend {
 public:
  std::string name() const override { return "generator"; }
  int64_t version() const override { return 1; }
  std::vector<LabelSchemaEntry> label_schema() const override { return {{"weight", {"heavy", "heaviest"}, ""}}; }
  int64_t max_frames(double rate) const override {
    return rate > 0 ? static_cast<int64_t>(std::floor(2 * rate)) + 1 : 200;
  }
  std::vector<GeneratedSequence> generate(const GenerationRequest& r) const override {
    std::vector<GeneratedSequence> out;
    for (uint32_t i = 0; i < r.count; ++i) {
      SyntheticCarryOptions o;
      o.seed = r.seed + i;
      o.rate_hz = 100;
      o.duration_s = 2;
      o.move_start_s = 0.5;
      o.move_end_s = 1.8;
      out.push_back({make_synthetic_carry(o), 1.3});
    }
    return out;
  }
};

class GenerateAnimationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_generate_animation_test_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "models");
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(root_);
  }
  void start(int max_message_bytes = 16 << 20) {
    ServerOptions o;
    o.listen = "";
    o.service.model_root = (root_ / "models").string();
    o.service.limits.max_count = 8;
    o.max_message_bytes = max_message_bytes;
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    server_->models().set_generator(std::make_shared<CarryGenerator>());
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  grpc::Status generate(const v1::GenerateRequest& request, v1::GenerateResponse* response) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    return stub_->Generate(&ctx, request, response);
  }
  static v1::GenerateRequest request(uint32_t count) {
    v1::GenerateRequest r;
    (*r.mutable_labels())["weight"] = "heavy";
    r.set_count(count);
    r.set_seed(3);
    for (const auto f : {v1::ANIMATION_FORMAT_SKELETON, v1::ANIMATION_FORMAT_BVH, v1::ANIMATION_FORMAT_GLB})
      r.mutable_animation()->add_formats(f);
    return r;
  }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

TEST_F(GenerateAnimationTest, EveryMotionGetsItsAnimationInEveryRequestedFormat) {
  start();
  v1::GenerateRequest r = request(2);
  r.mutable_animation()->set_frame_rate_hz(60);
  r.mutable_animation()->set_body_height_m(1.8);
  v1::GenerateResponse out;
  const grpc::Status s = generate(r, &out);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(out.sequences_size(), 2);
  ASSERT_EQ(out.animations_size(), 2);
  const uint32_t frames = static_cast<uint32_t>(std::floor(199 / 100.0 * 60 + 1e-9)) + 1;  // 2 s of 200 frames
  for (const v1::Animation& a : out.animations()) {
    const v1::SkeletonAnimation& k = a.skeleton();
    ASSERT_EQ(k.bones_size(), kHumanoidBoneCount);
    EXPECT_EQ(k.bones(0).name(), "root");
    EXPECT_EQ(k.bones(9).name(), "leftHand");
    EXPECT_EQ(k.bones(22).name(), "bowl");
    EXPECT_EQ(k.bones(22).parent(), 0);
    EXPECT_EQ(k.frames(), frames);
    EXPECT_DOUBLE_EQ(k.frame_rate_hz(), 60);
    EXPECT_DOUBLE_EQ(k.body_height_m(), 1.8);
    EXPECT_EQ(k.root_motion(), v1::ROOT_MOTION_WORLD);
    EXPECT_EQ(k.rotations_size(), static_cast<int>(frames) * kHumanoidBoneCount * 4);
    EXPECT_EQ(k.root_translations_size(), static_cast<int>(frames) * 3);
    EXPECT_EQ(k.bowl_translations_size(), static_cast<int>(frames) * 3);
    for (int i = 0; i < k.rotations_size(); i += 4) {
      double norm2 = 0;
      for (int c = 0; c < 4; ++c) norm2 += double{k.rotations(i + c)} * k.rotations(i + c);
      ASSERT_NEAR(norm2, 1, 1e-5);
    }
    EXPECT_EQ(a.bvh().rfind("HIERARCHY\nROOT root\n", 0), 0u);
    EXPECT_THAT(a.bvh(), HasSubstr("Frames: " + std::to_string(frames) + "\n"));
    EXPECT_EQ(a.glb().substr(0, 4), "glTF");
  }
  // The cost counted before the work bounds the response.
  const RequestCost cost = combined_cost(generate_cost(2, CarryGenerator().max_frames(0), 0),
                                         animation_cost(2, CarryGenerator().max_frames(60), r.animation()));
  EXPECT_GE(cost.response_bytes, out.ByteSizeLong());
  EXPECT_LT(cost.response_bytes, 3 * out.ByteSizeLong());
  // One rig for every clip of one height.
  for (int b = 0; b < kHumanoidBoneCount; ++b) {
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(out.animations(0).skeleton().bones(b).rest_offset(i),
                out.animations(1).skeleton().bones(b).rest_offset(i));
  }
}

TEST_F(GenerateAnimationTest, DefaultsAndInPlaceRootMotion) {
  start();
  v1::GenerateRequest r = request(1);
  r.mutable_animation()->clear_formats();
  r.mutable_animation()->add_formats(v1::ANIMATION_FORMAT_SKELETON);
  r.mutable_animation()->set_root_motion(v1::ROOT_MOTION_IN_PLACE);
  v1::GenerateResponse out;
  ASSERT_TRUE(generate(r, &out).ok());
  const v1::Animation& a = out.animations(0);
  EXPECT_DOUBLE_EQ(a.skeleton().frame_rate_hz(), 30);
  EXPECT_DOUBLE_EQ(a.skeleton().body_height_m(), 1.75);
  EXPECT_EQ(a.skeleton().root_motion(), v1::ROOT_MOTION_IN_PLACE);
  for (const float v : a.skeleton().root_translations()) EXPECT_EQ(v, 0.0f);
  EXPECT_TRUE(a.bvh().empty());
  EXPECT_TRUE(a.glb().empty());
  // Without an animation request: markers only.
  r.clear_animation();
  ASSERT_TRUE(generate(r, &out).ok());
  EXPECT_EQ(out.animations_size(), 0);
}

TEST_F(GenerateAnimationTest, BadAnimationRequestsNameTheFieldAndTheLimit) {
  start();
  const auto refused = [&](const v1::GenerateRequest& r) {
    v1::GenerateResponse out;
    const grpc::Status s = generate(r, &out);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    return s.error_message();
  };
  v1::GenerateRequest r = request(1);
  r.mutable_animation()->clear_formats();
  EXPECT_THAT(refused(r), HasSubstr("animation.formats: at least one"));
  r = request(1);
  r.mutable_animation()->add_formats(v1::ANIMATION_FORMAT_BVH);
  EXPECT_THAT(refused(r), HasSubstr("animation.formats[3]: ANIMATION_FORMAT_BVH is repeated"));
  r = request(1);
  r.mutable_animation()->set_formats(0, v1::ANIMATION_FORMAT_UNSPECIFIED);
  EXPECT_THAT(refused(r), HasSubstr("animation.formats[0]: must be"));
  r = request(1);
  r.mutable_animation()->set_frame_rate_hz(23.9);
  EXPECT_THAT(refused(r), HasSubstr("animation.frame_rate_hz: must be in [24, 240] Hz (got 23.9)"));
  r.mutable_animation()->set_frame_rate_hz(NAN);
  EXPECT_THAT(refused(r), HasSubstr("animation.frame_rate_hz"));
  r = request(1);
  r.mutable_animation()->set_body_height_m(2.06);
  EXPECT_THAT(refused(r), HasSubstr("animation.body_height_m: must be in [1.45, 2.05] m (got 2.06)"));
  r = request(1);
  r.mutable_animation()->set_root_motion(static_cast<v1::RootMotion>(7));
  EXPECT_THAT(refused(r), HasSubstr("animation.root_motion"));
}

TEST_F(GenerateAnimationTest, TheAnimationsCostIsCountedBeforeAnyWork) {
  start(512 << 10);
  v1::GenerateRequest r = request(8);
  r.mutable_animation()->set_frame_rate_hz(240);
  v1::GenerateResponse out;
  const grpc::Status s = generate(r, &out);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("count x animation.frame_rate_hz x animation.formats"));
  EXPECT_THAT(s.error_message(), HasSubstr("SKELETON+BVH+GLB"));
  EXPECT_THAT(s.error_message(), HasSubstr("message limit of 524288 bytes"));
  r.set_count(1);
  r.mutable_animation()->set_frame_rate_hz(24);
  EXPECT_TRUE(generate(r, &out).ok());  // one small clip fits
}

TEST(GeneratedAnimationOptionsTest, DefaultsOfAnEmptyRequest) {
  const CharacterAnimationOptions o = character_animation_options(v1::AnimationRequest{});
  EXPECT_DOUBLE_EQ(o.frame_rate_hz, 30);
  EXPECT_DOUBLE_EQ(o.body_height_m, 1.75);
  EXPECT_EQ(o.root_motion, RootMotion::kWorld);
}

}  // namespace
}  // namespace motion::server
