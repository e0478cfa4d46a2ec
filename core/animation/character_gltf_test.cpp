// The character glb: a valid container whose JSON holds the bone nodes, a
// skin of the 23 bones with inverse bind matrices of the rest pose, the body
// and bowl primitives bound to existing joints, and an animation with a key
// per frame. (The Khronos validator and Blender check the files in
// tests/exchange/.)
#include "core/animation/character_gltf.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/support/simulated_trials.h"

namespace motion {
namespace {

using nlohmann::json;

uint32_t word(const std::string& bytes, std::size_t at) {
  uint32_t w;
  std::memcpy(&w, bytes.data() + at, 4);
  return w;
}

TEST(CharacterGltfTest, WritesASkinnedAnimatedCharacter) {
  const CharacterAnimation a = animate_character(test::simulated_study_trial(), {60, RootMotion::kWorld, 1.75});
  const std::string glb = write_character_glb(a);
  ASSERT_GT(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(word(glb, 4), 2u);
  EXPECT_EQ(word(glb, 8), glb.size());
  const uint32_t json_length = word(glb, 12);
  EXPECT_EQ(word(glb, 16), 0x4E4F534Au);  // JSON
  const json doc = json::parse(glb.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(word(glb, bin_at + 4), 0x004E4942u);  // BIN
  EXPECT_EQ(word(glb, bin_at), doc["buffers"][0]["byteLength"].get<uint32_t>());
  ASSERT_EQ(doc["nodes"].size(), kHumanoidBoneCount + 1u);
  EXPECT_EQ(doc["nodes"][9]["name"], "leftHand");
  EXPECT_EQ(doc["nodes"][23]["skin"], 0);
  const json& skin = doc["skins"][0];
  EXPECT_EQ(skin["joints"].size(), static_cast<std::size_t>(kHumanoidBoneCount));
  const json& ibm = doc["accessors"][skin["inverseBindMatrices"].get<int>()];
  EXPECT_EQ(ibm["count"], kHumanoidBoneCount);
  EXPECT_EQ(ibm["type"], "MAT4");
  // The left hand's inverse bind matrix undoes its rest position.
  const json& view = doc["bufferViews"][ibm["bufferView"].get<int>()];
  float m[16];
  std::memcpy(m, glb.data() + bin_at + 8 + view["byteOffset"].get<std::size_t>() + 9 * 64, sizeof m);
  const Eigen::Vector3d hand = a.rig.rest_position(HumanoidBone::kLeftHand);
  EXPECT_NEAR(m[12], -hand.x(), 1e-6);
  EXPECT_NEAR(m[13], -hand.y(), 1e-6);
  EXPECT_EQ(doc["meshes"][0]["primitives"].size(), 2u);
  const json& animation = doc["animations"][0];
  std::set<int> rotated, translated;
  for (const json& c : animation["channels"])
    (c["target"]["path"] == "rotation" ? rotated : translated).insert(c["target"]["node"].get<int>());
  EXPECT_EQ(translated, (std::set<int>{0, 1, 22}));  // root, hips, bowl
  for (const HumanoidBone b : {HumanoidBone::kRoot, HumanoidBone::kHips, HumanoidBone::kLeftUpperArm,
                               HumanoidBone::kLeftLowerArm, HumanoidBone::kRightUpperLeg, HumanoidBone::kLeftFoot})
    EXPECT_TRUE(rotated.count(static_cast<int>(bone_index(b)))) << humanoid_bone_name(b);
  // The hands and toes continue their parents: the identity, no channel.
  EXPECT_FALSE(rotated.count(static_cast<int>(bone_index(HumanoidBone::kLeftHand))));
  EXPECT_FALSE(rotated.count(static_cast<int>(bone_index(HumanoidBone::kRightToes))));
  const json& times = doc["accessors"][animation["samplers"][0]["input"].get<int>()];
  EXPECT_EQ(times["count"], a.frames);
  EXPECT_NEAR(times["max"][0].get<double>(), static_cast<double>(a.frames - 1) / 60, 1e-5);
}

json document_of(const std::string& glb) { return json::parse(glb.substr(20, word(glb, 12))); }

// The rig part is built once per body height and thread: files of heights written in turn each hold
// their own rig's rest offsets, and a file written again is the same bytes.
TEST(CharacterGltfTest, FilesOfHeightsWrittenInTurnEachHoldTheirOwnRig) {
  const Trial trial = test::simulated_study_trial();
  const CharacterAnimation small = animate_character(trial, {30, RootMotion::kWorld, 1.55});
  const CharacterAnimation tall = animate_character(trial, {30, RootMotion::kWorld, 1.95});
  const std::string first = write_character_glb(small);
  const std::string other = write_character_glb(tall);
  EXPECT_EQ(write_character_glb(small), first);
  for (const auto& [animation, glb] : {std::pair{&small, &first}, std::pair{&tall, &other}}) {
    const json doc = document_of(*glb);
    const Eigen::Vector3d& thigh = animation->rig.bone(HumanoidBone::kLeftLowerLeg).rest_offset;
    const json& node = doc["nodes"][bone_index(HumanoidBone::kLeftLowerLeg)]["translation"];
    EXPECT_DOUBLE_EQ(node[1].get<double>(), thigh.y()) << animation->rig.body_height_m;
    EXPECT_EQ(doc["accessors"][doc["animations"][0]["samplers"][0]["input"].get<int>()]["count"], animation->frames);
  }
  EXPECT_NE(document_of(first)["nodes"][15]["translation"], document_of(other)["nodes"][15]["translation"]);
}

TEST(CharacterGltfTest, RefusesAnAnimationWithoutFrames) {
  CharacterAnimation empty;
  EXPECT_THROW(write_character_glb(empty), std::invalid_argument);
}

}  // namespace
}  // namespace motion
