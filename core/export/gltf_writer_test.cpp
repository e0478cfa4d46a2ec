// The glTF writer: the .glb re-imports through Assimp with the rig's node
// tree, one key per frame at frame / rate seconds, and the forward
// kinematics of the imported keys puts the hands within 2 cm of the solver's.
#include "core/export/gltf_writer.h"

#include <gtest/gtest.h>

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <map>
#include <string>

#include "core/export/export_test_support.h"

namespace motion {
namespace {

using Eigen::Vector3d;

struct Imported {
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  std::map<std::string, const aiNodeAnim*> channels;
};

void import_glb(const std::string& bytes, Imported& out) {
  out.scene = out.importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "glb");
  ASSERT_NE(out.scene, nullptr) << out.importer.GetErrorString();
  ASSERT_GE(out.scene->mNumAnimations, 1u);
  for (unsigned a = 0; a < out.scene->mNumAnimations; ++a) {
    const aiAnimation* anim = out.scene->mAnimations[a];
    for (unsigned c = 0; c < anim->mNumChannels; ++c)
      out.channels[anim->mChannels[c]->mNodeName.C_Str()] = anim->mChannels[c];
  }
}

// The node's transform in key `key`: its animated rotation and translation where it has them.
aiMatrix4x4 keyed_transform(const Imported& in, const aiNode* node, unsigned key) {
  aiVector3D scaling, translation;
  aiQuaternion rotation;
  node->mTransformation.Decompose(scaling, rotation, translation);
  const auto it = in.channels.find(node->mName.C_Str());
  if (it != in.channels.end()) {
    if (it->second->mNumRotationKeys > key) rotation = it->second->mRotationKeys[key].mValue;
    if (it->second->mNumPositionKeys > key) translation = it->second->mPositionKeys[key].mValue;
  }
  return aiMatrix4x4(scaling, rotation, translation);
}

Vector3d world_position(const Imported& in, const std::string& name, unsigned key) {
  const aiNode* node = in.scene->mRootNode->FindNode(name.c_str());
  EXPECT_NE(node, nullptr) << name;
  if (node == nullptr) return Vector3d::Zero();
  aiMatrix4x4 m;
  for (const aiNode* n = node; n != nullptr; n = n->mParent) m = keyed_transform(in, n, key) * m;
  return {m.a4, m.b4, m.c4};
}

TEST(GltfWriterTest, ReimportsWithTheNodeTreeTimingAndHandsWithin2cm) {
  const Trial trial = test::simulated_study_trial();
  const Skeleton skeleton = fit_skeleton(trial);
  const AnimationRig rig = make_animation_rig(skeleton, trial.frame_rate_hz);
  Imported in;
  import_glb(write_glb(rig), in);
  ASSERT_FALSE(HasFailure());
  for (const RigJoint& j : rig.joints) {
    const aiNode* node = in.scene->mRootNode->FindNode(j.name.c_str());
    ASSERT_NE(node, nullptr) << j.name;
    const std::string parent = j.parent < 0 ? "skeleton" : rig.joints[static_cast<std::size_t>(j.parent)].name;
    ASSERT_NE(node->mParent, nullptr);
    EXPECT_EQ(node->mParent->mName.C_Str(), parent) << j.name;
  }
  ASSERT_EQ(in.channels.size(), 15u);  // every joint but the five end joints
  const aiNodeAnim* pelvis = in.channels.at("pelvis");
  ASSERT_EQ(pelvis->mNumPositionKeys, static_cast<unsigned>(trial.frames));
  ASSERT_EQ(in.channels.at("left_elbow")->mNumRotationKeys, static_cast<unsigned>(trial.frames));
  const double ticks = in.scene->mAnimations[0]->mTicksPerSecond > 0 ? in.scene->mAnimations[0]->mTicksPerSecond : 1;
  EXPECT_NEAR(in.scene->mAnimations[0]->mDuration / ticks, (trial.frames - 1) / trial.frame_rate_hz, 1e-3);
  EXPECT_NEAR(pelvis->mPositionKeys[10].mTime / ticks, 10 / trial.frame_rate_hz, 1e-4);
  double worst = 0;
  for (unsigned key = 0; key < static_cast<unsigned>(trial.frames); key += 7) {
    for (const auto& [name, joint] : {std::pair{"left_hand", Joint::kLeftHand}, {"right_hand", Joint::kRightHand}}) {
      const Vector3d got = trial_from_rig(world_position(in, name, key));
      worst = std::max(worst, (got - test::skeleton_joint(skeleton, key, joint)).norm());
    }
  }
  EXPECT_LT(worst, 0.02);
  std::printf("glb re-imported by Assimp: worst hand error %.3g mm\n", worst * 1000);
}

TEST(GltfWriterTest, RefusesARigWithoutFrames) { EXPECT_THROW(write_glb(AnimationRig{}), std::invalid_argument); }

}  // namespace
}  // namespace motion
