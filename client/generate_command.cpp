// motionctl generate: new carries for a condition from the served generator,
// one file per motion (DIR/motion_0000.<format> ...): csv, c3d or json for the
// markers; bvh, glb or skeleton (.skeleton.json, the SkeletonAnimation as
// protobuf JSON) for the character animation the server makes
// (GenerateRequest.animation: --fps, --in-place, --height); --render also
// draws each motion's markers as a stick figure.
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/model_version_flags.h"
#include "client/motion_picture.h"
#include "client/wire_sequence.h"
#include "core/io/atomic_file.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/vicon_csv.h"
#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

namespace v1 = motion::v1;

struct GenerateOptions {
  std::string weight, balance, size, out_dir, format = "csv", model;
  uint64_t seed = 0;
  uint32_t count = 1;
  double rate = 0;
  std::optional<double> bowl_x, bowl_y, facing, truncation, fps, height;
  bool in_place = false;
  std::vector<double> to, heights;  // scene: the bowl's end (lab x, y) and both table heights
  ModelVersionFlags version;
  std::string render_format, render_view = "three-quarter";
};

void add_options(CLI::App& generate, GenerateOptions& o) {
  generate.add_option("--weight", o.weight, "heavy, heavier, heaviest");
  generate.add_option("--balance", o.balance, "balanced, unbalanced");
  generate.add_option("--size", o.size, "the bowl's size, S, M, L or XL (a generator conditioned on it)");
  generate.add_option("--seed", o.seed, "seed (same seed and model version: same motion)")->capture_default_str();
  generate.add_option("--count", o.count, "motions")->check(CLI::Range(1u, 100000u))->capture_default_str();
  generate.add_option("--rate", o.rate, "output frame rate for real-time playback (0: native 32 frames)");
  generate.add_option("--model", o.model, "generator model name");
  generate.add_option("--truncation", o.truncation,
                      "latent truncation: 0 (none) or 0.1-10; smaller is more typical, less varied (default: the "
                      "model's, see `models --json`)");
  o.version.add_options(generate);
  generate.add_option("--bowl-x", o.bowl_x, "placement: lab x (m) of the bowl's first sample");
  generate.add_option("--bowl-y", o.bowl_y, "placement: lab y (m) of the bowl's first sample");
  generate.add_option("--facing", o.facing,
                      "placement: rotation about z of the carry direction (rad); with --to the direction the person "
                      "faces at the start");
  generate.add_option("--to", o.to, "scene: X,Y lab position (m) where the bowl ends (a generator with scene inputs)")
      ->expected(2)
      ->delimiter(',');
  generate.add_option("--heights", o.heights, "scene: A,B heights (m) of the start and end tables")
      ->expected(2)
      ->delimiter(',');
  generate.add_option("--out", o.out_dir, "output folder")->required();
  generate
      .add_option("--format", o.format,
                  "csv, c3d or json (the markers); bvh, glb or skeleton (the server's character animation on its "
                  "humanoid rig, Y up, metres)")
      ->check(CLI::IsMember({"csv", "c3d", "json", "bvh", "glb", "skeleton"}))
      ->capture_default_str();
  generate.add_option("--fps", o.fps,
                      "bvh/glb/skeleton: animation frames per second, 24-240 (default: the server's, 30)");
  generate.add_flag("--in-place", o.in_place, "bvh/glb/skeleton: the root stays at the origin facing +Z");
  generate.add_option("--height", o.height, "bvh/glb/skeleton: the character's height, 1.45-2.05 m (default 1.75)");
  generate.add_option("--render", o.render_format, "also draw each motion as a stick figure: png, svg or gif")
      ->check(CLI::IsMember({"png", "svg", "gif"}));
  generate.add_option("--view", o.render_view, "--render view: front, side, top, three-quarter")
      ->check(CLI::IsMember({"front", "side", "top", "three-quarter"}))
      ->capture_default_str();
}

bool is_animation(const std::string& format) { return format == "bvh" || format == "glb" || format == "skeleton"; }

// Motion `index`'s animation from the response as `path`; a line saying what was written.
std::string write_animation(const std::string& path, const std::string& format, const v1::GenerateResponse& response,
                            int index) {
  if (index >= response.animations_size())
    throw std::runtime_error("the server sent no animation for motion " + std::to_string(index));
  const v1::Animation& a = response.animations(index);
  if (format == "bvh") {
    write_file_atomically(path, a.bvh());
  } else if (format == "glb") {
    write_file_atomically(path, a.glb());
  } else {
    std::string json;  // the skeleton animation
    google::protobuf::util::JsonPrintOptions options;
    options.add_whitespace = true;
    if (!google::protobuf::util::MessageToJsonString(a.skeleton(), &json, options).ok()) {
      throw std::runtime_error("cannot write the skeleton animation as JSON");
    }
    write_file_atomically(path, json);
  }
  return "wrote " + path + " (character animation, " + format + ", " +
         std::to_string(std::filesystem::file_size(path)) + " bytes)\n";
}

v1::GenerateRequest generate_request(const GenerateOptions& o) {
  v1::GenerateRequest request;
  if (!o.weight.empty()) (*request.mutable_labels())["weight"] = o.weight;
  if (!o.balance.empty()) (*request.mutable_labels())["balance"] = o.balance;
  if (!o.size.empty()) (*request.mutable_labels())["size"] = o.size;
  request.set_seed(o.seed);
  request.set_count(o.count);
  request.set_output_frame_rate_hz(o.rate);
  request.set_model(o.model);
  o.version.fill(*request.mutable_version());
  if (o.truncation) request.set_truncation(*o.truncation);
  if (is_animation(o.format)) {
    v1::AnimationRequest& a = *request.mutable_animation();
    a.add_formats(o.format == "bvh"   ? v1::ANIMATION_FORMAT_BVH
                  : o.format == "glb" ? v1::ANIMATION_FORMAT_GLB
                                      : v1::ANIMATION_FORMAT_SKELETON);
    if (o.fps) a.set_frame_rate_hz(*o.fps);
    if (o.height) a.set_body_height_m(*o.height);
    a.set_root_motion(o.in_place ? v1::ROOT_MOTION_IN_PLACE : v1::ROOT_MOTION_WORLD);
  }
  if (o.bowl_x || o.bowl_y || o.facing || !o.to.empty() || !o.heights.empty()) {
    v1::Placement& p = *request.mutable_placement();
    p.set_bowl_start_x_m(o.bowl_x.value_or(0));
    p.set_bowl_start_y_m(o.bowl_y.value_or(0));
    p.set_facing_rad(o.facing.value_or(0));
    if (o.to.size() == 2) {
      p.set_bowl_end_x_m(o.to[0]);
      p.set_bowl_end_y_m(o.to[1]);
    }
    if (o.heights.size() == 2) {
      p.set_start_table_height_m(o.heights[0]);
      p.set_end_table_height_m(o.heights[1]);
    }
  }
  return request;
}

// Writes motion `index` as <stem>.<format> (and its picture with --render).
void write_motion(const GenerateOptions& o, const v1::GenerateRequest& request, const v1::GenerateResponse& response,
                  int index) {
  Trial t = to_trial(response.sequences(index));
  const double duration = index < response.durations_s_size() ? response.durations_s(index) : t.duration_s();
  char name[64];
  std::snprintf(name, sizeof name, "motion_%04d", index);
  const std::string stem = (std::filesystem::path(o.out_dir) / name).string();
  const std::string path = stem + (o.format == "skeleton" ? ".skeleton.json" : "." + o.format);
  if (is_animation(o.format)) {
    std::fputs(write_animation(path, o.format, response, index).c_str(), stdout);
  } else if (o.format == "csv") {
    write_vicon_csv_file(path, t);
  } else if (o.format == "c3d") {
    write_c3d_file(path, t);
  } else {
    for (const auto& [k, v] : request.labels()) set_trial_label(t.labels, k, v);
    write_trial_json_file(path, t, {duration, request.seed(), index, response.model_name(), response.model_version()});
  }
  if (!is_animation(o.format)) {
    std::printf("wrote %s (%lld frames x %lld markers at %.3f Hz, %.3f s)\n", path.c_str(),
                static_cast<long long>(t.frames), static_cast<long long>(t.markers()), t.frame_rate_hz, duration);
  }
  if (o.render_format.empty()) return;
  const std::string picture_path = stem + "." + o.render_format;
  const std::size_t frames = draw_motion(picture_path, o.render_format, o.render_view, t);
  std::printf("drew %s (%zu frames)\n", picture_path.c_str(), frames);
}

int generate(const Connection& connection, const GenerateOptions& o) {
  if (!o.render_format.empty() && !can_draw_motions()) {
    std::cerr << "motionctl: --render: this motionctl was built without drawing (MOTION_CLIENT_RENDER=OFF); "
                 "the motion-tools image has one that draws\n";
    return kLocalInput;
  }
  const v1::GenerateRequest request = generate_request(o);
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::GenerateResponse response;
  const grpc::Status s = stub->Generate(&ctx, request, &response);
  if (!s.ok()) return report(s);
  try {
    std::filesystem::create_directories(o.out_dir);
    for (int i = 0; i < response.sequences_size(); ++i) write_motion(o, request, response, i);
  } catch (const std::exception& e) {
    std::cerr << "motionctl: " << e.what() << "\n";
    return kLocalInput;
  }
  std::printf("%d motion(s) from %s version %lld, seed %llu\n", response.sequences_size(),
              response.model_name().c_str(), static_cast<long long>(response.model_version()),
              static_cast<unsigned long long>(request.seed()));
  return kOk;
}

}  // namespace

void add_generate_command(CLI::App& app, const Connection& connection, int& result) {
  auto o = std::make_shared<GenerateOptions>();
  auto* command = app.add_subcommand("generate", "generate carries for a condition");
  add_options(*command, *o);
  command->callback([o, &connection, &result] { result = generate(connection, *o); });
}

}  // namespace motion::client
