#include "core/export/gltf_writer.h"

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>

#include <memory>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace motion {
namespace {

aiVector3D ai_vector(const Eigen::Vector3d& v) {
  return {static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z())};
}

aiQuaternion ai_quaternion(const Eigen::Quaterniond& q) {
  return {static_cast<ai_real>(q.w()), static_cast<ai_real>(q.x()), static_cast<ai_real>(q.y()),
          static_cast<ai_real>(q.z())};
}

// The rig's joints as nodes at their rest offsets, below a root node "skeleton" (glTF ids are shared by nodes and
// animations). The scene owns them: every node deletes its children.
aiNode* node_tree(const AnimationRig& rig) {
  std::vector<aiNode*> nodes(rig.joints.size());
  std::vector<std::vector<aiNode*>> children(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    nodes[j] = new aiNode(rig.joints[j].name);
    const Eigen::Vector3d at = rig.joints[j].parent < 0 ? rig.root_positions.front() : rig.joints[j].offset;
    aiMatrix4x4::Translation(ai_vector(at), nodes[j]->mTransformation);
    if (rig.joints[j].parent >= 0) children[static_cast<std::size_t>(rig.joints[j].parent)].push_back(nodes[j]);
  }
  for (std::size_t j = 0; j < rig.joints.size(); ++j)
    if (!children[j].empty()) nodes[j]->addChildren(static_cast<unsigned>(children[j].size()), children[j].data());
  auto* root = new aiNode("skeleton");
  root->addChildren(1, nodes.data());
  return root;
}

aiNodeAnim* joint_channel(const AnimationRig& rig, std::size_t joint) {
  auto* channel = new aiNodeAnim;
  channel->mNodeName = rig.joints[joint].name;
  const auto frames = static_cast<unsigned>(rig.frames);
  channel->mNumRotationKeys = frames;
  channel->mRotationKeys = new aiQuatKey[frames];
  for (unsigned f = 0; f < frames; ++f)
    channel->mRotationKeys[f] = aiQuatKey(f, ai_quaternion(rig.rotations[f][joint]));
  if (rig.joints[joint].parent < 0) {
    channel->mNumPositionKeys = frames;
    channel->mPositionKeys = new aiVectorKey[frames];
    for (unsigned f = 0; f < frames; ++f) channel->mPositionKeys[f] = aiVectorKey(f, ai_vector(rig.root_positions[f]));
  }
  return channel;
}

// One key per frame; a tick is a frame.
aiAnimation* animation(const AnimationRig& rig) {
  auto* anim = new aiAnimation;
  anim->mName = "motion";
  anim->mTicksPerSecond = rig.frame_rate_hz;
  anim->mDuration = static_cast<double>(rig.frames - 1);
  std::vector<aiNodeAnim*> channels;
  for (std::size_t j = 0; j < rig.joints.size(); ++j)
    if (!rig.joints[j].end) channels.push_back(joint_channel(rig, j));
  anim->mNumChannels = static_cast<unsigned>(channels.size());
  anim->mChannels = new aiNodeAnim*[channels.size()];
  std::copy(channels.begin(), channels.end(), anim->mChannels);
  return anim;
}

}  // namespace

std::string write_glb(const AnimationRig& rig) {
  if (rig.frames < 1 || rig.joints.empty()) throw std::invalid_argument("write_glb: the rig has no frames");
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = node_tree(rig);
  scene->mNumAnimations = 1;
  scene->mAnimations = new aiAnimation* [1] { animation(rig) };
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), "glb2");
  if (blob == nullptr) throw std::runtime_error(std::string("glTF export failed: ") + exporter.GetErrorString());
  return {static_cast<const char*>(blob->data), blob->size};
}

void write_glb_file(const std::string& path, const AnimationRig& rig) { write_file_atomically(path, write_glb(rig)); }

}  // namespace motion
