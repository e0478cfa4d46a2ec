// motionctl: the command line of the motion service.
//
//   motionctl [--addr HOST:PORT] [--deadline S] [--token T | --token-file F] [--tls [--ca F]] COMMAND
//     classify FILE...     Vicon CSV or C3D trials; prints label and probabilities per task
//     generate             --weight W --balance B --seed N --count K [--rate HZ] [--truncation T]
//                          [--bowl-x M --bowl-y M --facing RAD] --out DIR --format csv|c3d|json|bvh|glb; one file
//                          per motion (bvh, glb: the fitted skeleton, core/export/animation_file.h),
//                          DIR/motion_0000.<format> ...; JSON: {frame_rate_hz, frames, marker_names,
//                          positions (frame-major x,y,z in metres, as the wire), duration_s, labels,
//                          seed, index, model, version}
//     train                streaming training of a classifier or (--target generator) the generator, with a
//                          live progress bar (Ctrl-C cancels; a generator job's checkpoint resumes with
//                          --resume-job)
//     models | reload      the served models (policy, labels, serving versions); rescan the model root
//     models set-label MODEL LABEL VERSION   point a label at a version (VERSION 0 removes it)
//     models set-policy MODEL POLICY         latest, latest:N, specific:V[,V...] or default
//     models rollback MODEL [--to V] [--label L]   move the label (default: "stable" when the model
//                          has it) or else the policy back to V (default: the newest older version
//                          that loads and is not unserved); durable, needs the token
//     health               the standard gRPC health check
//     watch FILE | --follow   replay a recording (or stdin frames) as a live ClassifyStream and print the
//                          carries' events as they arrive (client/watch_command.cpp)
//     bench                N concurrent workers for a duration (closed loop, or open loop at --rate
//                          calls/s) on classify, generate or health: throughput, p50/p90/p99
//
// Exit codes: 0 success, 1 internal / unknown error, 2 local input error (a
// file that cannot be read or written), 3 server unreachable or deadline
// exceeded, 4 invalid argument, 5 failed precondition (e.g. no model), 6
// unauthenticated or permission denied, 7 resource exhausted (busy), 8 not
// found, 9 cancelled, 10 not serving (health); CLI usage errors use CLI11's
// codes (>= 100).
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "client/load_test.h"
#include "client/watch_command.h"
#include "core/export/animation_file.h"
#include "core/mocap/c3d.h"
#include "core/mocap/markers.h"
#include "core/mocap/subject_prefix.h"
#include "core/mocap/synthetic_carry.h"
#include "core/mocap/trial_file.h"
#include "core/mocap/trial_json.h"
#include "core/mocap/vicon_csv.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motion/v1/motion.grpc.pb.h"
#include "render/trial_render.h"

namespace {

using json = nlohmann::json;
namespace v1 = motion::v1;

enum Exit {
  kOk = 0,
  kInternal = 1,
  kLocalInput = 2,
  kUnavailable = 3,
  kInvalidArgument = 4,
  kFailedPrecondition = 5,
  kUnauthenticated = 6,
  kResourceExhausted = 7,
  kNotFound = 8,
  kCancelled = 9,
  kNotServing = 10,
};

int exit_code(const grpc::Status& s) {
  switch (s.error_code()) {
    case grpc::StatusCode::OK:
      return kOk;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return kUnavailable;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE:
      return kInvalidArgument;
    case grpc::StatusCode::FAILED_PRECONDITION:
      return kFailedPrecondition;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return kUnauthenticated;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return kResourceExhausted;
    case grpc::StatusCode::NOT_FOUND:
      return kNotFound;
    case grpc::StatusCode::CANCELLED:
      return kCancelled;
    default:
      return kInternal;
  }
}

const char* code_text(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::UNAVAILABLE:
      return "server unavailable";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "deadline exceeded";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "invalid argument";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "failed precondition";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "unauthenticated";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "permission denied";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "resource exhausted";
    case grpc::StatusCode::NOT_FOUND:
      return "not found";
    case grpc::StatusCode::CANCELLED:
      return "cancelled";
    default:
      return "error";
  }
}

int report(const grpc::Status& s) {
  if (s.ok()) return kOk;
  std::cerr << "motionctl: " << code_text(s.error_code()) << ": " << s.error_message() << "\n";
  return exit_code(s);
}

struct Common {
  std::string addr = "localhost:50051";
  double deadline_s = 30;
  std::string token, token_file;
  bool tls = false;
  std::string ca_file;

  // index >= 0: a channel of its own (its own connection), for concurrent streams.
  std::shared_ptr<grpc::Channel> channel(int index = -1) const {
    std::shared_ptr<grpc::ChannelCredentials> creds;
    if (tls || !ca_file.empty()) {
      grpc::SslCredentialsOptions ssl;
      if (!ca_file.empty()) {
        std::ifstream in(ca_file);
        if (!in) throw std::runtime_error("cannot read CA file '" + ca_file + "'");
        std::ostringstream s;
        s << in.rdbuf();
        ssl.pem_root_certs = s.str();
      }
      creds = grpc::SslCredentials(ssl);
    } else {
      creds = grpc::InsecureChannelCredentials();
    }
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(64 << 20);
    args.SetMaxSendMessageSize(64 << 20);
    if (index >= 0) args.SetInt("motionctl.channel_index", index);
    return grpc::CreateCustomChannel(addr, creds, args);
  }

  // The token, the file read once (bench calls this from every worker for every call).
  std::string bearer() const {
    if (!token.empty()) return token;
    if (token_file.empty()) return "";
    std::call_once(token_file_read_, [this] {
      std::ifstream in(token_file);
      if (!in) throw std::runtime_error("cannot read token file '" + token_file + "'");
      std::getline(in, token_from_file_);
      while (!token_from_file_.empty() && (token_from_file_.back() == '\r' || token_from_file_.back() == ' ')) {
        token_from_file_.pop_back();
      }
    });
    return token_from_file_;
  }
  mutable std::once_flag token_file_read_;
  mutable std::string token_from_file_;

  // A deadline is always set (--deadline; train: --deadline or 24 h).
  void prepare(grpc::ClientContext& ctx, double override_s = 0) const {
    const double s = override_s > 0 ? override_s : deadline_s;
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::microseconds(static_cast<int64_t>(std::max(0.001, s) * 1e6)));
    const std::string b = bearer();
    if (!b.empty()) ctx.AddMetadata("authorization", "Bearer " + b);
  }
};

// A trial as a wire Sequence: canonical markers only (others dropped, subject prefixes stripped).
v1::Sequence to_sequence(const motion::Trial& t) {
  v1::Sequence s;
  s.set_id(t.id);
  s.set_frame_rate_hz(t.frame_rate_hz);
  s.set_frames(static_cast<uint32_t>(t.frames));
  std::vector<int64_t> columns;
  for (int64_t m = 0; m < t.markers(); ++m) {
    const std::string name(motion::strip_subject_prefix(t.marker_names[static_cast<std::size_t>(m)]));
    const bool canonical =
        std::find(motion::kMarkerNames.begin(), motion::kMarkerNames.end(), name) != motion::kMarkerNames.end();
    bool seen = false;
    for (const auto& n : s.marker_names()) seen = seen || n == name;
    if (canonical && !seen) {
      columns.push_back(m);
      s.add_marker_names(name);
    }
  }
  if (columns.empty()) {
    throw std::runtime_error("trial '" + t.id + "' has none of the canonical 16 markers (LFHD ... BOWL)");
  }
  for (int64_t f = 0; f < t.frames; ++f)
    for (int64_t m : columns)
      for (int a = 0; a < 3; ++a) s.add_positions(static_cast<float>(t.at(f, m, a)));
  return s;
}

motion::Trial to_trial(const v1::Sequence& s) {
  motion::Trial t;
  t.id = s.id();
  t.frame_rate_hz = s.frame_rate_hz();
  t.frames = s.frames();
  for (const auto& n : s.marker_names()) t.marker_names.push_back(n);
  if (t.marker_names.empty()) t.marker_names.assign(motion::kMarkerNames.begin(), motion::kMarkerNames.end());
  t.positions.assign(s.positions().begin(), s.positions().end());
  return t;
}

// motionctl train --target generator: the GeneratorHyperparameters flags
// (the shared --epochs, --batch, --lr, --augment, --seed and --held-out are
// filled in by the train command).
struct GeneratorTrainFlags {
  uint32_t n_critic = 0;
  std::optional<double> lambda, truncation;
  std::string variant, condition, output, model, resume_job;
  bool unconditional = false;
  double mismatch_weight = 0, mismatch_margin = 0, aux_weight = 0, foot_contact_weight = 0;
  uint64_t max_critic_steps = 0;

  void add_options(CLI::App& train) {
    const char* g = "generator (--target generator)";
    train.add_option("--n-critic", n_critic, "critic batches per generator step (server default 15)")->group(g);
    train.add_option("--lambda", lambda, "gradient-penalty weight (default 10)")->group(g);
    train.add_option("--variant", variant, "wgan-gp, wgan-gp-bn or dcgan")->group(g);
    train.add_option("--condition", condition, "condition fields in order, e.g. weight,balance,size")->group(g);
    train.add_flag("--unconditional", unconditional, "no condition vector")->group(g);
    train.add_option("--mismatch-weight", mismatch_weight, "matching-aware critic weight")->group(g);
    train.add_option("--mismatch-margin", mismatch_margin, "hinge margin of the mismatch term")->group(g);
    train.add_option("--aux-classifier-weight", aux_weight, "auxiliary cell classifier weight")->group(g);
    train.add_option("--foot-contact-weight", foot_contact_weight, "foot-contact loss weight")->group(g);
    train.add_option("--output", output, "markers, rigid-markers or rigid-grounded")->group(g);
    train.add_option("--truncation", truncation, "the published default truncation (0 or 0.1-10)")->group(g);
    train.add_option("--max-critic-steps", max_critic_steps, "stop after this many critic steps")->group(g);
    train.add_option("--model", model, "model folder to publish into (default generator-cond)")->group(g);
    train.add_option("--resume-job", resume_job, "continue from that job's training checkpoint")->group(g);
  }

  void fill(v1::GeneratorHyperparameters& h) const {
    h.set_n_critic(n_critic);
    if (lambda) h.set_gp_lambda(*lambda);
    h.set_variant(variant);
    std::stringstream fields(condition);
    for (std::string f; std::getline(fields, f, ',');)
      if (!f.empty()) h.add_condition(f);
    h.set_unconditional(unconditional);
    h.set_mismatch_weight(mismatch_weight);
    h.set_mismatch_margin(mismatch_margin);
    h.set_aux_classifier_weight(aux_weight);
    h.set_foot_contact_weight(foot_contact_weight);
    h.set_output(output);
    if (truncation) h.set_truncation(*truncation);
    h.set_max_critic_steps(max_critic_steps);
    h.set_model(model);
    h.set_resume_job(resume_job);
  }
};

// One progress line of a Train stream (the bar, the epoch, the figures of the job's kind).
std::string train_progress_line(const v1::TrainProgress& p, bool generator) {
  const int width = 30;
  std::string bar(static_cast<std::size_t>(std::clamp(p.ratio(), 0.0, 1.0) * width), '#');
  bar.resize(width, '.');
  const auto m = [&](const char* k) { return p.metrics().count(k) ? p.metrics().at(k) : 0.0; };
  char line[256];
  if (p.phase() != "train") {
    std::snprintf(line, sizeof line, "data  [%s] %3.0f%%", bar.c_str(), p.ratio() * 100);
  } else if (generator) {
    std::snprintf(line, sizeof line, "train [%s] epoch %u/%u W %.4f D %.4f G %.4f eta %.0fs", bar.c_str(), p.epoch(),
                  p.epochs(), m("wasserstein"), m("critic_loss"), m("generator_loss"), p.eta_s());
  } else {
    std::snprintf(line, sizeof line, "train [%s] epoch %u/%u loss %.4f acc %.3f val %.3f eta %.0fs", bar.c_str(),
                  p.epoch(), p.epochs(), m("train_loss"), m("train_accuracy"), m("val_accuracy"), p.eta_s());
  }
  return line;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

void print_model_line(const v1::ModelInfo& m);

// Sends one UpdateModelVersions call and prints the model after it.
int update_versions(Common& common, const v1::UpdateModelVersionsRequest& request) {
  auto stub = v1::MotionService::NewStub(common.channel());
  grpc::ClientContext ctx;
  common.prepare(ctx);
  v1::UpdateModelVersionsResponse response;
  const grpc::Status s = stub->UpdateModelVersions(&ctx, request, &response);
  if (!s.ok()) return report(s);
  print_model_line(response.model());
  return kOk;
}

// The newest version on disk older than `than` that neither failed to load
// nor is unserved (e.g. refused by the promotion gate), or 0.
int64_t previous_version(const v1::ModelInfo& m, int64_t than) {
  int64_t best = 0;
  const auto& unserved = m.unserved_versions();
  for (int64_t v : m.versions()) {
    const bool skipped = std::find(unserved.begin(), unserved.end(), v) != unserved.end();
    if (v < than && v > best && !m.failed_versions().count(v) && !skipped) best = v;
  }
  return best;
}

// rollback: the label (given, or "stable" when the model has it) moves to the
// target, else the policy becomes specific:target.
int rollback(Common& common, const std::string& model, int64_t to, std::string label) {
  auto stub = v1::MotionService::NewStub(common.channel());
  grpc::ClientContext ctx;
  common.prepare(ctx);
  v1::ListModelsResponse models;
  const grpc::Status s = stub->ListModels(&ctx, v1::ListModelsRequest{}, &models);
  if (!s.ok()) return report(s);
  const auto it = std::find_if(models.models().begin(), models.models().end(),
                               [&](const v1::ModelInfo& m) { return m.name() == model; });
  if (it == models.models().end()) {
    std::cerr << "motionctl: no model named '" << model << "'\n";
    return kNotFound;
  }
  if (label.empty() && it->version_labels().count("stable")) label = "stable";
  const int64_t from = label.empty()                       ? it->version()
                       : it->version_labels().count(label) ? it->version_labels().at(label)
                                                           : it->version();
  if (to == 0) to = previous_version(*it, from);
  if (to == 0) {
    std::cerr << "motionctl: " << model << " has no version older than " << from << " to roll back to\n";
    return kFailedPrecondition;
  }
  v1::UpdateModelVersionsRequest request;
  request.set_model(model);
  if (label.empty()) {
    request.set_policy("specific:" + std::to_string(to));
  } else {
    (*request.mutable_set_labels())[label] = to;
  }
  const int rc = update_versions(common, request);
  if (rc == kOk) {
    std::cerr << model << ": " << (label.empty() ? "policy" : "label " + label) << " moved from version " << from
              << " back to " << to << "\n";
  }
  return rc;
}

void add_version_commands(CLI::App& models, Common& common, int& result) {
  auto model = std::make_shared<std::string>();
  auto label = std::make_shared<std::string>();
  auto policy = std::make_shared<std::string>();
  auto version = std::make_shared<int64_t>(0);
  auto* set_label = models.add_subcommand("set-label", "point a label at a version, durably (needs the token)");
  set_label->add_option("model", *model, "model name")->required();
  set_label->add_option("label", *label, "label, e.g. stable or canary")->required();
  set_label->add_option("version", *version, "version (0 removes the label)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  set_label->callback([&common, &result, model, label, version] {
    v1::UpdateModelVersionsRequest request;
    request.set_model(*model);
    (*request.mutable_set_labels())[*label] = *version;
    result = update_versions(common, request);
  });
  auto* set_policy = models.add_subcommand("set-policy", "set a model's version policy, durably (needs the token)");
  set_policy->add_option("model", *model, "model name")->required();
  set_policy->add_option("policy", *policy, "latest, latest:N, specific:V[,V...] or default")->required();
  set_policy->callback([&common, &result, model, policy] {
    v1::UpdateModelVersionsRequest request;
    request.set_model(*model);
    request.set_policy(*policy);
    result = update_versions(common, request);
  });
  auto* back = models.add_subcommand("rollback", "serve an older version again, durably (needs the token)");
  back->add_option("model", *model, "model name")->required();
  back->add_option("--to", *version, "the version (default: the newest older one that loads)")
      ->check(CLI::PositiveNumber);
  back->add_option("--label", *label, "the label to move (default: stable when the model has it, else the policy)");
  back->callback([&common, &result, model, label, version] { result = rollback(common, *model, *version, *label); });
}

// One line per model: name, kind, default version, task, state, policy, serving versions, labels.
void print_model_line(const v1::ModelInfo& m) {
  std::string serving, labels;
  for (int64_t v : m.serving_versions()) serving += (serving.empty() ? "" : ",") + std::to_string(v);
  std::vector<std::pair<std::string, int64_t>> sorted(m.version_labels().begin(), m.version_labels().end());
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [k, v] : sorted) labels += (labels.empty() ? " " : ",") + k + "=" + std::to_string(v);
  std::printf("%-22s %-10s v%-4lld %-9s %s policy %s serving [%s]%s%s%s\n", m.name().c_str(), m.kind().c_str(),
              static_cast<long long>(m.version()), m.task().c_str(),
              m.state() == v1::MODEL_STATE_AVAILABLE ? "available" : "failed", m.policy().c_str(), serving.c_str(),
              labels.c_str(), m.error().empty() ? "" : ": ", m.error().c_str());
}
}  // namespace

int main(int argc, char** argv) {
  Common common;
  CLI::App app{"motionctl: the command line of the motion service (motiond)"};
  app.require_subcommand(1);
  app.add_option("--addr", common.addr, "server HOST:PORT")->envname("MOTION_ADDR")->capture_default_str();
  app.add_option("--deadline", common.deadline_s, "seconds per call (train: 24 h unless given)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--token", common.token, "bearer token for train and reload")->envname("MOTION_TOKEN");
  app.add_option("--token-file", common.token_file, "file holding the bearer token");
  app.add_flag("--tls", common.tls, "use TLS (system roots unless --ca)");
  app.add_option("--ca", common.ca_file, "PEM root certificates (implies --tls)");

  int result = kOk;

  // ---- classify
  std::vector<std::string> files;
  std::vector<std::string> tasks;
  bool as_json = false;
  auto* classify = app.add_subcommand("classify", "classify recorded carries (Vicon CSV or C3D)");
  classify->add_option("files", files, "trial files")->required();
  classify->add_option("--task", tasks, "weight, balance, strategy (default: all served)");
  classify->add_flag("--json", as_json, "one JSON object per file");
  int64_t model_version = 0;
  std::string version_label;
  const auto add_version_options = [&](CLI::App* cmd) {
    auto* number =
        cmd->add_option("--model-version", model_version, "answer with this model version")->check(CLI::PositiveNumber);
    cmd->add_option("--model-label", version_label, "answer with the version carrying this label (e.g. canary)")
        ->excludes(number);
  };
  const auto set_version = [&](v1::ModelVersion* v) {
    if (model_version > 0) v->set_number(model_version);
    if (!version_label.empty()) v->set_label(version_label);
  };
  add_version_options(classify);
  classify->callback([&] {
    // One request per file, so one unusable trial (e.g. without C7) does not
    // hide the answers for the others; the exit code is that of the last failure.
    auto stub = v1::MotionService::NewStub(common.channel());
    for (const auto& f : files) {
      v1::ClassifyRequest request;
      set_version(request.mutable_version());
      try {
        *request.add_sequences() = to_sequence(motion::read_trial_file(f));
      } catch (const std::exception& e) {
        std::cerr << "motionctl: " << e.what() << "\n";
        result = kLocalInput;
        continue;
      }
      for (const auto& t : tasks) request.add_tasks(t);
      grpc::ClientContext ctx;
      common.prepare(ctx);
      v1::ClassifyResponse response;
      const grpc::Status s = stub->Classify(&ctx, request, &response);
      if (!s.ok()) {
        std::cerr << f << ": ";
        result = report(s);
        continue;
      }
      for (int i = 0; i < response.results_size(); ++i) {
        const auto& r = response.results(i);
        if (as_json) {
          json j;
          j["file"] = f;
          for (const auto& t : r.results()) {
            json p;
            for (int c = 0; c < t.classes_size(); ++c) p[t.classes(c)] = t.probabilities(c);
            j["results"][t.task()] = {
                {"label", t.label()}, {"probabilities", p}, {"model", t.model_name()}, {"version", t.model_version()}};
          }
          std::cout << j.dump() << "\n";
          continue;
        }
        std::cout << f << "\n";
        for (const auto& t : r.results()) {
          std::printf("  %-9s %-11s", t.task().c_str(), t.label().c_str());
          for (int c = 0; c < t.classes_size(); ++c) std::printf(" %s=%.3f", t.classes(c).c_str(), t.probabilities(c));
          std::printf("  (%s v%lld)\n", t.model_name().c_str(), static_cast<long long>(t.model_version()));
        }
      }
    }
  });

  // ---- generate
  std::string weight, balance, out_dir, format = "csv", gen_model;
  uint64_t seed = 0;
  uint32_t count = 1;
  double rate = 0;
  std::optional<double> bowl_x, bowl_y, facing, truncation;
  auto* generate = app.add_subcommand("generate", "generate carries for a condition");
  generate->add_option("--weight", weight, "heavy, heavier, heaviest");
  generate->add_option("--balance", balance, "balanced, unbalanced");
  generate->add_option("--seed", seed, "seed (same seed and model version: same motion)")->capture_default_str();
  generate->add_option("--count", count, "motions")->check(CLI::Range(1u, 100000u))->capture_default_str();
  generate->add_option("--rate", rate, "output frame rate for real-time playback (0: native 32 frames)");
  generate->add_option("--model", gen_model, "generator model name");
  generate->add_option("--truncation", truncation,
                       "latent truncation: 0 (none) or 0.1-10; smaller is more typical, less varied (default: the "
                       "model's, see `models --json`)");
  add_version_options(generate);
  generate->add_option("--bowl-x", bowl_x, "placement: lab x (m) of the bowl's first sample");
  generate->add_option("--bowl-y", bowl_y, "placement: lab y (m) of the bowl's first sample");
  generate->add_option("--facing", facing, "placement: rotation about z of the carry direction (rad)");
  generate->add_option("--out", out_dir, "output folder")->required();
  generate
      ->add_option("--format", format,
                   "csv, c3d or json (the markers); bvh or glb (the fitted skeleton as an animation, Y up, metres)")
      ->check(CLI::IsMember({"csv", "c3d", "json", "bvh", "glb"}))
      ->capture_default_str();
  std::string render_format, render_view = "three-quarter";
  generate->add_option("--render", render_format, "also draw each motion as a stick figure: png, svg or gif")
      ->check(CLI::IsMember({"png", "svg", "gif"}));
  generate->add_option("--view", render_view, "--render view: front, side, top, three-quarter")
      ->check(CLI::IsMember({"front", "side", "top", "three-quarter"}))
      ->capture_default_str();
  generate->callback([&] {
    v1::GenerateRequest request;
    if (!weight.empty()) (*request.mutable_labels())["weight"] = weight;
    if (!balance.empty()) (*request.mutable_labels())["balance"] = balance;
    request.set_seed(seed);
    request.set_count(count);
    request.set_output_frame_rate_hz(rate);
    request.set_model(gen_model);
    set_version(request.mutable_version());
    if (truncation) request.set_truncation(*truncation);
    if (bowl_x || bowl_y || facing) {
      request.mutable_placement()->set_bowl_start_x_m(bowl_x.value_or(0));
      request.mutable_placement()->set_bowl_start_y_m(bowl_y.value_or(0));
      request.mutable_placement()->set_facing_rad(facing.value_or(0));
    }
    auto stub = v1::MotionService::NewStub(common.channel());
    grpc::ClientContext ctx;
    common.prepare(ctx);
    v1::GenerateResponse response;
    const grpc::Status s = stub->Generate(&ctx, request, &response);
    if (!s.ok()) {
      result = report(s);
      return;
    }
    try {
      std::filesystem::create_directories(out_dir);
      for (int i = 0; i < response.sequences_size(); ++i) {
        motion::Trial t = to_trial(response.sequences(i));
        const double duration = i < response.durations_s_size() ? response.durations_s(i) : t.duration_s();
        char stem[64];
        std::snprintf(stem, sizeof stem, "motion_%04d", i);
        const std::string path = (std::filesystem::path(out_dir) / stem).string() + "." + format;
        if (format == "csv") {
          motion::write_vicon_csv_file(path, t);
        } else if (format == "c3d") {
          motion::write_c3d_file(path, t);
        } else if (format == "bvh" || format == "glb") {
          motion::write_animation_file(path, t);
        } else {
          for (const auto& [k, v] : request.labels()) motion::set_trial_label(t.labels, k, v);
          motion::write_trial_json_file(path, t,
                                        {duration, request.seed(), i, response.model_name(), response.model_version()});
        }
        std::printf("wrote %s (%lld frames x %lld markers at %.3f Hz, %.3f s)\n", path.c_str(),
                    static_cast<long long>(t.frames), static_cast<long long>(t.markers()), t.frame_rate_hz, duration);
        if (!render_format.empty()) {
          motion::render::RenderOptions picture;
          picture.view = motion::render::parse_view(render_view);
          if (render_format == "gif") {
            picture.width = 360;
            picture.height = 270;
          }
          const std::string picture_path = (std::filesystem::path(out_dir) / stem).string() + "." + render_format;
          const motion::render::RenderResult r = motion::render::render_trial_file(picture_path, t, picture);
          std::printf("drew %s (%zu frames)\n", picture_path.c_str(), r.frames.size());
        }
      }
      std::printf("%d motion(s) from %s version %lld, seed %llu\n", response.sequences_size(),
                  response.model_name().c_str(), static_cast<long long>(response.model_version()),
                  static_cast<unsigned long long>(request.seed()));
    } catch (const std::exception& e) {
      std::cerr << "motionctl: " << e.what() << "\n";
      result = kLocalInput;
    }
  });

  // ---- train
  std::string target = "weight", dataset, split, architecture;
  uint32_t epochs = 0, batch = 0, augment = 0, participants = 0, held_out = 0, patience = 0;
  uint64_t corpus_seed = 0, train_seed = 0;
  double lr = 0, dropout = 0.5;
  bool publish = false;
  auto* train = app.add_subcommand("train", "train a classifier or the generator on the server (Ctrl-C cancels)");
  train->add_option("--target", target, "weight, balance, strategy or generator")->capture_default_str();
  train->add_option("--dataset", dataset, "dataset folder relative to the server's data root");
  train->add_option("--corpus-seed", corpus_seed, "simulated corpus seed (without --dataset)");
  train->add_option("--participants", participants, "simulated corpus participants (1-13)");
  train->add_option("--epochs", epochs, "epochs (server default 100)");
  train->add_option("--batch", batch, "mini-batch size");
  train->add_option("--lr", lr, "learning rate");
  train->add_option("--augment", augment, "augmentation copies per trial (0: none)");
  train->add_option("--dropout", dropout, "dropout")->capture_default_str();
  train->add_option("--seed", train_seed, "training seed");
  train->add_option("--patience", patience, "early stopping patience");
  train->add_option("--split", split, "study or participants");
  train->add_option("--held-out", held_out, "participants held out (--split participants)");
  train->add_option("--architecture", architecture, "hierarchical or lstm");
  train->add_flag("--publish", publish,
                  "publish the result as the model's next version (it serves only when it passes the promotion gate)");
  bool force = false;
  train->add_flag("--force", force, "with --publish: serve the new version even when the promotion gate refuses");
  GeneratorTrainFlags generator_flags;
  generator_flags.add_options(*train);
  train->callback([&] {
    v1::TrainRequest request;
    request.set_target(target);
    if (!dataset.empty()) {
      request.set_dataset(dataset);
    } else {
      request.mutable_simulated()->set_seed(corpus_seed);
      request.mutable_simulated()->set_participants(participants);
    }
    auto* h = request.mutable_classifier();
    h->set_epochs(epochs);
    h->set_batch_size(batch);
    h->set_learning_rate(lr);
    h->set_augmentation_factor(augment);
    h->set_dropout(dropout);
    h->set_seed(train_seed);
    h->set_patience(patience);
    h->set_split(split);
    h->set_held_out_participants(held_out);
    h->set_architecture(architecture);
    if (target == "generator") {
      request.clear_classifier();
      v1::GeneratorHyperparameters& g = *request.mutable_generator();
      generator_flags.fill(g);
      g.set_epochs(epochs);
      g.set_batch_size(batch);
      g.set_learning_rate(lr);
      g.set_augmentation_factor(augment);
      g.set_seed(train_seed);
      if (train->get_option("--held-out")->count() > 0) g.set_held_out_participants(held_out);
    }
    request.set_publish(publish);
    request.set_force(force);
    auto stub = v1::MotionService::NewStub(common.channel());
    grpc::ClientContext ctx;
    const bool deadline_given = app.get_option("--deadline")->count() > 0;
    common.prepare(ctx, deadline_given ? 0 : 24 * 3600.0);
    std::signal(SIGINT, on_sigint);
    std::atomic<bool> finished{false};
    std::thread watcher([&] {
      while (!finished) {
        if (g_interrupted) {
          ctx.TryCancel();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    auto reader = stub->Train(&ctx, request);
    v1::TrainEvent event;
    const bool tty = ::isatty(2);
    std::string job, checkpoint;
    while (reader->Read(&event)) {
      if (event.has_progress()) {
        std::cerr << (tty ? "\r\033[K" : "") << train_progress_line(event.progress(), target == "generator")
                  << (tty ? "" : "\n") << std::flush;
      } else if (event.has_checkpoint() && !event.checkpoint().path().empty()) {
        checkpoint = event.checkpoint().path();
      } else if (event.has_started()) {
        job = event.started().job_id();
        std::cerr << (tty ? "\n" : "") << "job " << event.started().job_id() << ": " << event.started().model_name()
                  << ", " << event.started().trials() << " trials (" << event.started().rejected() << " rejected)\n";
      } else if (event.has_finished()) {
        const auto& f = event.finished();
        std::cerr << (tty ? "\n" : "");
        json j = {{"model", f.model_name()}, {"published", f.published()}, {"version", f.version()}};
        for (const auto& [k, v] : f.metrics()) j["metrics"][k] = v;
        if (f.has_gate()) {
          const auto& g = f.gate();
          j["serving"] = g.passed();
          j["gate"] = {{"passed", g.passed()},
                       {"forced", g.forced()},
                       {"reason", g.reason()},
                       {"serving_version", g.serving_version()},
                       {"candidate_accuracy", g.candidate_accuracy()},
                       {"serving_accuracy", g.serving_accuracy()},
                       {"tolerance", g.tolerance()},
                       {"reference", g.reference()}};
          std::cerr << "promotion gate: " << g.reason() << "\n";
        }
        std::cout << j.dump() << "\n";
      } else if (event.has_failed()) {
        std::cerr << (tty ? "\n" : "") << "training failed: " << event.failed().reason() << "\n";
      }
    }
    const grpc::Status s = reader->Finish();
    finished = true;
    watcher.join();
    if (!s.ok() && !checkpoint.empty()) {
      std::cerr << "\nthe job's training checkpoint " << checkpoint << " (under the model root) is kept: "
                << "continue with --resume-job " << job << "\n";
    }
    if (g_interrupted && s.error_code() == grpc::StatusCode::CANCELLED) {
      std::cerr << "\ntraining cancelled; the served model is unchanged\n";
      result = kCancelled;
      return;
    }
    result = report(s);
  });

  // ---- models / reload
  auto* models = app.add_subcommand("models", "list the served models");
  models->add_flag("--json", as_json, "as JSON");
  models->callback([&] {
    if (!models->get_subcommands().empty()) return;  // set-label, set-policy, rollback
    auto stub = v1::MotionService::NewStub(common.channel());
    grpc::ClientContext ctx;
    common.prepare(ctx);
    v1::ListModelsResponse response;
    const grpc::Status s = stub->ListModels(&ctx, v1::ListModelsRequest{}, &response);
    if (!s.ok()) {
      result = report(s);
      return;
    }
    for (const auto& m : response.models()) {
      if (as_json) {
        json j = {
            {"name", m.name()}, {"kind", m.kind()}, {"version", m.version()}, {"task", m.task()}, {"error", m.error()}};
        j["versions"] = std::vector<int64_t>(m.versions().begin(), m.versions().end());
        j["classes"] = std::vector<std::string>(m.classes().begin(), m.classes().end());
        for (const auto& [k, v] : m.provenance()) j["provenance"][k] = v;
        for (const auto& [k, v] : m.metrics()) j["metrics"][k] = v;
        for (const auto& l : m.labels())
          j["labels"][l.name()] = std::vector<std::string>(l.values().begin(), l.values().end());
        j["policy"] = m.policy();
        j["policy_from_file"] = m.policy_from_file();
        j["version_labels"] = json::object();
        for (const auto& [k, v] : m.version_labels()) j["version_labels"][k] = v;
        j["serving_versions"] = std::vector<int64_t>(m.serving_versions().begin(), m.serving_versions().end());
        j["unserved_versions"] = std::vector<int64_t>(m.unserved_versions().begin(), m.unserved_versions().end());
        for (const auto& [k, v] : m.failed_versions()) j["failed_versions"][std::to_string(k)] = v;
        std::cout << j.dump() << "\n";
        continue;
      }
      print_model_line(m);
    }
  });
  add_version_commands(*models, common, result);
  auto* reload = app.add_subcommand("reload", "rescan the server's model root (needs the token)");
  reload->callback([&] {
    auto stub = v1::MotionService::NewStub(common.channel());
    grpc::ClientContext ctx;
    common.prepare(ctx);
    v1::ReloadModelsResponse response;
    const grpc::Status s = stub->ReloadModels(&ctx, v1::ReloadModelsRequest{}, &response);
    if (!s.ok()) {
      result = report(s);
      return;
    }
    bool all_ok = true;
    for (const auto& m : response.models()) {
      std::printf("%-22s v%lld -> v%lld %s%s\n", m.name().c_str(), static_cast<long long>(m.previous_version()),
                  static_cast<long long>(m.version()), m.ok() ? "ok" : "FAILED: ", m.error().c_str());
      all_ok = all_ok && m.ok();
    }
    if (!all_ok) result = kFailedPrecondition;
  });

  // ---- health
  std::string health_service;
  auto* health = app.add_subcommand("health", "gRPC health check (exit 10 unless SERVING)");
  health->add_option("--service", health_service, "service name (default: the server as a whole)");
  health->callback([&] {
    auto stub = grpc::health::v1::Health::NewStub(common.channel());
    grpc::ClientContext ctx;
    common.prepare(ctx);
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(health_service);
    grpc::health::v1::HealthCheckResponse response;
    const grpc::Status s = stub->Check(&ctx, request, &response);
    if (!s.ok()) {
      result = report(s);
      return;
    }
    std::cout << grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status()) << "\n";
    result = response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kOk : kNotServing;
  });

  // ---- bench
  int workers = 4;
  double duration_s = 10;
  double bench_rate = 0;
  std::string bench_method = "classify", bench_file;
  auto* bench = app.add_subcommand("bench", "load test: N concurrent workers for a duration");
  bench->add_option("--workers", workers, "concurrent workers")->check(CLI::Range(1, 1024))->capture_default_str();
  bench->add_option("--duration", duration_s, "seconds")->check(CLI::PositiveNumber)->capture_default_str();
  bench
      ->add_option("--method", bench_method,
                   "classify, generate, or health (the standard health check: the transport's own cost)")
      ->check(CLI::IsMember({"classify", "generate", "health"}))
      ->capture_default_str();
  bench
      ->add_option("--rate", bench_rate,
                   "open loop: offer this many calls per second in all, spread over the workers, and time each "
                   "call from its scheduled start when the server falls behind (0: closed loop, each worker "
                   "sends as soon as its last call returns)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bench->add_option("--file", bench_file, "trial to classify (default: a synthetic 10 s carry at 119.88 Hz)");
  bench->callback([&] {
    v1::ClassifyRequest classify_request;
    if (!bench_file.empty()) {
      try {
        *classify_request.add_sequences() = to_sequence(motion::read_trial_file(bench_file));
      } catch (const std::exception& e) {
        std::cerr << "motionctl: " << e.what() << "\n";
        result = kLocalInput;
        return;
      }
    } else {
      motion::SyntheticCarryOptions o;
      o.duration_s = 1200 / o.rate_hz;  // 1,200 frames
      o.move_start_s = 2;
      o.move_end_s = 6;
      *classify_request.add_sequences() = to_sequence(motion::make_synthetic_carry(o));
    }
    v1::GenerateRequest generate_request;
    (*generate_request.mutable_labels())["weight"] = "heavy";
    (*generate_request.mutable_labels())["balance"] = "balanced";
    generate_request.set_count(1);
    grpc::health::v1::HealthCheckRequest health_request;
    motion::client::LoadTestOptions load;
    load.workers = workers;
    load.duration_s = duration_s;
    load.rate_per_s = bench_rate;
    auto channel = common.channel();
    auto make_call = [&](int w) -> motion::client::LoadTestCall {
      // One channel per worker (separate connections), as independent clients.
      std::shared_ptr<grpc::Channel> mine = w == 0 ? channel : common.channel();
      auto call = [&common](auto& stub, auto method, const auto& request, auto response) {
        grpc::ClientContext ctx;
        common.prepare(ctx);
        const grpc::Status s = ((*stub).*method)(&ctx, request, &response);
        return s.ok() ? std::string() : std::string(code_text(s.error_code())) + ": " + s.error_message();
      };
      if (bench_method == "health") {
        auto stub = std::shared_ptr(grpc::health::v1::Health::NewStub(mine));
        return [=, &health_request] {
          return call(stub, &grpc::health::v1::Health::Stub::Check, health_request,
                      grpc::health::v1::HealthCheckResponse());
        };
      }
      auto stub = std::shared_ptr(v1::MotionService::NewStub(mine));
      if (bench_method == "classify") {
        return [=, &classify_request] {
          return call(stub, &v1::MotionService::Stub::Classify, classify_request, v1::ClassifyResponse());
        };
      }
      return [=, &generate_request] {
        return call(stub, &v1::MotionService::Stub::Generate, generate_request, v1::GenerateResponse());
      };
    };
    motion::client::LoadTestResult r = motion::client::run_load_test(load, make_call);
    const int failed = r.failed();
    std::vector<double>& latencies = r.latencies_ms;
    std::printf("%s: %d workers, %s, %.1f s: %zu ok, %d failed, %.1f req/s\n", bench_method.c_str(), workers,
                bench_rate > 0 ? ("open loop at " + std::to_string(static_cast<int64_t>(bench_rate)) + " /s").c_str()
                               : "closed loop",
                r.elapsed_s, latencies.size(), failed, static_cast<double>(latencies.size()) / r.elapsed_s);
    if (!latencies.empty()) {
      std::printf("latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", motion::client::percentile(latencies, 0.5),
                  motion::client::percentile(latencies, 0.9), motion::client::percentile(latencies, 0.99),
                  *std::max_element(latencies.begin(), latencies.end()));
    }
    if (bench_rate > 0 && r.behind_schedule > 0) {
      std::printf("  %lld calls sent more than 0.1 ms behind schedule (the server could not keep up)\n",
                  static_cast<long long>(r.behind_schedule));
    }
    for (const auto& [k, v] : r.errors) std::printf("  %d x %s\n", v, k.c_str());
    if (latencies.empty()) result = failed ? kUnavailable : kInternal;
  });

  // ---- watch (client/watch_command.cpp)
  motion::client::add_watch_command(app,
                                    {[&common](int index) { return common.channel(index); },
                                     [&common](grpc::ClientContext& ctx) { common.prepare(ctx, 30 * 86400.0); },
                                     [](const grpc::Status& s) { return report(s); }},
                                    result);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "motionctl: " << e.what() << "\n";
    return kLocalInput;
  }
  return result;
}
