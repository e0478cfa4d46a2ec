#include "core/animation/character_gltf.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/animation/character_mesh.h"

namespace motion {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// The binary chunk and the JSON arrays that describe it. A buffer may continue an earlier one: its bytes,
// and accessor and view indices after the earlier's, so a file's fixed part is built once.
class GltfBuffer {
 public:
  GltfBuffer() = default;
  static GltfBuffer continuing(const GltfBuffer& earlier, std::size_t more_bytes) {
    GltfBuffer b;
    b.bin_.reserve(earlier.bin_.size() + more_bytes);
    b.bin_ = earlier.bin_;
    b.accessor_base_ = earlier.accessor_base_ + earlier.accessors_.size();
    b.view_base_ = earlier.view_base_ + earlier.views_.size();
    return b;
  }
  // Appends `count` elements of `type` ("SCALAR", "VEC3", ...) of `component`
  // bytes each; returns the accessor's index.
  int add(const void* data, std::size_t bytes, int component_type, const std::string& type, std::size_t count,
          int target = 0) {
    pad();
    json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    const auto* p = static_cast<const uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    views_.push_back(view);
    accessors_.push_back({{"bufferView", view_base_ + views_.size() - 1},
                          {"componentType", component_type},
                          {"count", count},
                          {"type", type}});
    return static_cast<int>(accessor_base_ + accessors_.size() - 1);
  }
  int add_floats(const std::vector<float>& values, const std::string& type, int width, bool bounds, int target = 0) {
    const int a = add(values.data(), values.size() * sizeof(float), kFloat, type,
                      values.size() / static_cast<std::size_t>(width), target);
    if (bounds) set_bounds(a, values, width);
    return a;
  }
  void pad() {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
  }
  void set_normalized(int accessor) { own(accessor)["normalized"] = true; }
  const std::vector<uint8_t>& bin() const { return bin_; }
  // This buffer's accessors and views (not the earlier's) as JSON array items, comma-separated.
  std::string accessor_items() const { return items(accessors_); }
  std::string view_items() const { return items(views_); }

 private:
  static std::string items(const json& array) {
    const std::string text = array.dump();
    return text.substr(1, text.size() - 2);
  }
  json& own(int accessor) { return accessors_[static_cast<std::size_t>(accessor) - accessor_base_]; }
  void set_bounds(int accessor, const std::vector<float>& values, int width) {
    std::vector<float> lo(static_cast<std::size_t>(width), std::numeric_limits<float>::max());
    std::vector<float> hi(static_cast<std::size_t>(width), std::numeric_limits<float>::lowest());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(width);
      lo[c] = std::min(lo[c], values[i]);
      hi[c] = std::max(hi[c], values[i]);
    }
    own(accessor)["min"] = lo;
    own(accessor)["max"] = hi;
  }

  std::vector<uint8_t> bin_;
  json views_ = json::array(), accessors_ = json::array();
  std::size_t accessor_base_ = 0, view_base_ = 0;
};

json bone_nodes(const HumanoidRig& rig) {
  json nodes = json::array();
  for (std::size_t b = 0; b < rig.bones.size(); ++b) {
    const Eigen::Vector3d& t = rig.bones[b].rest_offset;
    json node = {{"name", rig.bones[b].name}, {"translation", {t.x(), t.y(), t.z()}}};
    json children = json::array();
    for (std::size_t c = 0; c < rig.bones.size(); ++c)
      if (rig.bones[c].parent == static_cast<int>(b)) children.push_back(c);
    if (!children.empty()) node["children"] = children;
    nodes.push_back(node);
  }
  return nodes;
}

// The inverse of every bone's rest transform (a translation: the rest pose has no rotation), column-major.
int inverse_bind_matrices(const HumanoidRig& rig, GltfBuffer& buffer) {
  std::vector<float> m;
  for (std::size_t b = 0; b < rig.bones.size(); ++b) {
    const Eigen::Vector3f p = rig.rest_position(b).cast<float>();
    const float column_major[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x(), -p.y(), -p.z(), 1};
    m.insert(m.end(), column_major, column_major + 16);
  }
  return buffer.add_floats(m, "MAT4", 16, false);
}

// Every vertex bound to one joint with weight 1 (unsigned bytes, normalised: 255 is 1).
json primitive(const SkinnedMesh& mesh, int material, GltfBuffer& buffer) {
  std::vector<float> positions;
  std::vector<uint8_t> joints, weights;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    positions.insert(positions.end(), mesh.positions[v].data(), mesh.positions[v].data() + 3);
    joints.insert(joints.end(), {mesh.joints[v], 0, 0, 0});
    weights.insert(weights.end(), {255, 0, 0, 0});
  }
  const std::size_t n = mesh.positions.size();
  const int weight_accessor = buffer.add(weights.data(), weights.size(), kUnsignedByte, "VEC4", n, kArrayBuffer);
  buffer.set_normalized(weight_accessor);
  json attributes = {
      {"POSITION", buffer.add_floats(positions, "VEC3", 3, true, kArrayBuffer)},
      {"JOINTS_0", buffer.add(joints.data(), joints.size(), kUnsignedByte, "VEC4", n, kArrayBuffer)},
      {"WEIGHTS_0", weight_accessor},
  };
  const int indices = buffer.add(mesh.indices.data(), mesh.indices.size() * sizeof(uint16_t), kUnsignedShort, "SCALAR",
                                 mesh.indices.size(), kElementArrayBuffer);
  return {{"attributes", attributes}, {"indices", indices}, {"material", material}, {"mode", 4}};
}

// A bone whose rotation stays the identity (to 1e-9 rad: the unit quaternion's vector part, sin(angle / 2),
// below 5e-10) needs no rotation channel: its node has none.
bool rotates(const CharacterAnimation& a, std::size_t bone) {
  for (const CharacterPose& pose : a.poses)
    if (pose.rotation[bone].vec().squaredNorm() > 2.5e-19) return true;
  return false;
}

json animation(const CharacterAnimation& a, GltfBuffer& buffer) {
  std::vector<float> times;
  for (int64_t f = 0; f < a.frames; ++f) times.push_back(static_cast<float>(static_cast<double>(f) / a.frame_rate_hz));
  const int input = buffer.add_floats(times, "SCALAR", 1, true);
  json samplers = json::array(), channels = json::array();
  const auto add_channel = [&](std::size_t bone, const char* path, const std::vector<float>& values, int width) {
    const int output = buffer.add_floats(values, width == 4 ? "VEC4" : "VEC3", width, false);
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", bone}, {"path", path}}}});
  };
  std::vector<float> keys;
  keys.reserve(a.poses.size() * 4);
  for (std::size_t b = 0; b < a.rig.bones.size(); ++b) {
    if (rotates(a, b)) {
      keys.clear();
      for (const CharacterPose& pose : a.poses) {
        const Eigen::Vector4f q = pose.rotation[b].normalized().coeffs().cast<float>();  // x y z w, as glTF
        keys.insert(keys.end(), q.data(), q.data() + 4);
      }
      add_channel(b, "rotation", keys, 4);
    }
    if (a.rig.bones[b].translates) {
      keys.clear();
      for (const CharacterPose& pose : a.poses) {
        const Eigen::Vector3f t = pose.translation[b].cast<float>();
        keys.insert(keys.end(), t.data(), t.data() + 3);
      }
      add_channel(b, "translation", keys, 3);
    }
  }
  return {{"name", "motion"}, {"samplers", samplers}, {"channels", channels}};
}

void append_chunk(std::string& out, uint32_t type, const void* data, std::size_t bytes) {
  const auto length = static_cast<uint32_t>(bytes);
  out.append(reinterpret_cast<const char*>(&length), 4);
  out.append(reinterpret_cast<const char*>(&type), 4);
  out.append(static_cast<const char*>(data), bytes);
}

std::string glb_container(std::string text, const std::vector<uint8_t>& bin) {
  while (text.size() % 4 != 0) text += ' ';
  std::string out;
  const std::size_t total = 12 + 8 + text.size() + 8 + bin.size();
  out.reserve(total);
  const uint32_t header[3] = {0x46546C67u, 2u, static_cast<uint32_t>(total)};
  out.append(reinterpret_cast<const char*>(header), sizeof header);
  append_chunk(out, 0x4E4F534Au, text.data(), text.size());
  append_chunk(out, 0x004E4942u, bin.data(), bin.size());
  return out;
}

// What depends on the rig alone (nodes, skin, materials, meshes and their bytes): everything but the animation.
struct RigPart {
  HumanoidRig rig;
  std::string head;              // the document's JSON up to its closing brace, without accessors and views
  std::string accessors, views;  // the rig's accessors and buffer views, as array items
  GltfBuffer buffer;
};

RigPart make_rig_part(const HumanoidRig& rig) {
  RigPart part{rig, {}, {}, {}, {}};
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "motion character animation"}}}};
  json nodes = bone_nodes(rig);
  const std::size_t body = nodes.size();
  nodes.push_back({{"name", "body"}, {"mesh", 0}, {"skin", 0}});
  doc["nodes"] = nodes;
  doc["scene"] = 0;
  doc["scenes"] = json::array({{{"name", "character"}, {"nodes", {0, body}}}});
  json joints = json::array();
  for (std::size_t b = 0; b < rig.bones.size(); ++b) joints.push_back(b);
  doc["skins"] = json::array({{{"name", "humanoid"},
                               {"joints", joints},
                               {"skeleton", 0},
                               {"inverseBindMatrices", inverse_bind_matrices(rig, part.buffer)}}});
  doc["materials"] = json::array({
      {{"name", "body"},
       {"pbrMetallicRoughness", {{"baseColorFactor", {0.62, 0.66, 0.72, 1.0}}, {"metallicFactor", 0.0}}}},
      {{"name", "bowl"},
       {"pbrMetallicRoughness", {{"baseColorFactor", {0.85, 0.45, 0.2, 1.0}}, {"metallicFactor", 0.0}}}},
  });
  json primitives = json::array({primitive(character_body_mesh(rig), 0, part.buffer)});
  primitives.push_back(primitive(character_bowl_mesh(rig), 1, part.buffer));
  doc["meshes"] = json::array({{{"name", "character"}, {"primitives", primitives}}});
  part.head = doc.dump();
  part.head.pop_back();
  part.accessors = part.buffer.accessor_items();
  part.views = part.buffer.view_items();
  return part;
}

bool same_rig(const HumanoidRig& a, const HumanoidRig& b) {
  if (a.body_height_m != b.body_height_m) return false;
  for (std::size_t i = 0; i < a.bones.size(); ++i) {
    const RigBone &x = a.bones[i], &y = b.bones[i];
    if (x.name != y.name || x.parent != y.parent || x.rest_offset != y.rest_offset || x.end_offset != y.end_offset ||
        x.translates != y.translates) {
      return false;
    }
  }
  return true;
}

// The rig part of the last rig this thread wrote (a server writes many files of one body height).
const RigPart& rig_part(const HumanoidRig& rig) {
  thread_local std::optional<RigPart> last;
  if (!last || !same_rig(last->rig, rig)) last = make_rig_part(rig);
  return *last;
}

}  // namespace

std::string write_character_glb(const CharacterAnimation& a) {
  if (a.frames < 1 || a.poses.size() != static_cast<std::size_t>(a.frames)) {
    throw std::invalid_argument("write_character_glb: the animation has no frames");
  }
  const RigPart& part = rig_part(a.rig);
  // The channels' keys: at most a rotation and a translation per bone, and the times.
  GltfBuffer buffer =
      GltfBuffer::continuing(part.buffer, a.poses.size() * (a.rig.bones.size() * 7 + 1) * sizeof(float) + 64);
  const json motion = animation(a, buffer);
  buffer.pad();
  std::string text = part.head;
  text += R"(,"animations":[)" + motion.dump() + "]";
  const auto append_array = [&text](const char* key, const std::string& rig_items, const std::string& items) {
    text +=
        std::string(",\"") + key + "\":[" + rig_items + (rig_items.empty() || items.empty() ? "" : ",") + items + "]";
  };
  append_array("accessors", part.accessors, buffer.accessor_items());
  append_array("bufferViews", part.views, buffer.view_items());
  text += R"(,"buffers":[{"byteLength":)" + std::to_string(buffer.bin().size()) + "}]}";
  return glb_container(std::move(text), buffer.bin());
}

}  // namespace motion
