// motionctl train: a Train job on the server (a classifier, or with --target
// generator the conditional WGAN-GP), its progress drawn as a live bar on
// stderr and its result as one JSON line on stdout. Ctrl-C cancels the job;
// a generator job's last checkpoint resumes with --resume-job.
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/train_progress.h"
#include "core/generate/gan_hyperparameters.h"
#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

namespace v1 = motion::v1;

// Hyperparameters whose flags the train command shares with classifier
// training (--epochs, --batch, --lr, --augment, --held-out); it fills them in.
bool shared_with_classifiers(const GanHyperparameter& h) {
  return h.name == "epochs" || h.name == "batch_size" || h.name == "learning_rate" || h.name == "augmentation_factor" ||
         h.name == "held_out_participants";
}

// Sets the numeric field of GeneratorHyperparameters named `name`.
void set_number_field(v1::GeneratorHyperparameters& h, std::string_view name, double value) {
  const google::protobuf::FieldDescriptor* field = h.GetDescriptor()->FindFieldByName(std::string(name));
  const google::protobuf::Reflection* reflection = h.GetReflection();
  switch (field->cpp_type()) {
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT32:
      return reflection->SetUInt32(&h, field, static_cast<uint32_t>(value));
    case google::protobuf::FieldDescriptor::CPPTYPE_UINT64:
      return reflection->SetUInt64(&h, field, static_cast<uint64_t>(value));
    default:
      return reflection->SetDouble(&h, field, value);
  }
}

// motionctl train --target generator: the GeneratorHyperparameters flags
// (the shared --epochs, --batch, --lr, --augment, --seed and --held-out are
// filled in by the train command). The numeric ones come from
// gan_hyperparameters.h; unset, the server takes its default.
struct GeneratorTrainFlags {
  std::array<std::optional<double>, kGanHyperparameters.size()> numbers;
  std::optional<double> truncation;
  std::string variant, condition, output, model, resume_job, scale_centre;
  bool unconditional = false, scene_inputs = false;

  void add_options(CLI::App& train) {
    const char* g = "generator (--target generator)";
    for (std::size_t i = 0; i < kGanHyperparameters.size(); ++i) {
      const GanHyperparameter& h = kGanHyperparameters[i];
      if (!h.in_proto || shared_with_classifiers(h)) continue;
      const auto check = [&h](std::string& text) { return gan_hyperparameter_text_problem(h, text); };
      train
          .add_option("--" + std::string(h.flag), numbers[i],
                      std::string(h.help) + " (server default " + gan_number_text(h.default_value) + ")")
          ->check(CLI::Validator(check, gan_range_text(h)))
          ->group(g);
    }
    train.add_option("--variant", variant, "wgan-gp, wgan-gp-bn or dcgan")->group(g);
    train.add_option("--condition", condition, "condition fields in order, e.g. weight,balance,size")->group(g);
    train.add_flag("--unconditional", unconditional, "no condition vector")->group(g);
    train.add_flag("--scene-inputs", scene_inputs, "also condition on the scene (train on varied scenes)")->group(g);
    train.add_option("--output", output, "markers, rigid-markers, rigid-grounded, rigid-reach or rigid-legs")->group(g);
    train.add_option("--scale-centre", scale_centre, "augmentation scales about the trunk centre or the floor")
        ->check(CLI::IsMember({"trunk", "floor"}))
        ->group(g);
    train.add_option("--truncation", truncation, "the published default truncation (0 or 0.1-10)")->group(g);
    train.add_option("--model", model, "model folder to publish into (default generator-cond)")->group(g);
    train.add_option("--resume-job", resume_job, "continue from that job's training checkpoint")->group(g);
  }

  void fill(v1::GeneratorHyperparameters& h) const {
    for (std::size_t i = 0; i < kGanHyperparameters.size(); ++i) {
      if (numbers[i]) set_number_field(h, kGanHyperparameters[i].name, *numbers[i]);
    }
    h.set_variant(variant);
    std::stringstream fields(condition);
    for (std::string f; std::getline(fields, f, ',');)
      if (!f.empty()) h.add_condition(f);
    h.set_unconditional(unconditional);
    h.set_scene_inputs(scene_inputs);
    h.set_output(output);
    h.set_scale_centre(scale_centre);
    if (truncation) h.set_truncation(*truncation);
    h.set_model(model);
    h.set_resume_job(resume_job);
  }
};
struct TrainOptions {
  std::string target = "weight", dataset, split, architecture;
  uint32_t epochs = 0, batch = 0, augment = 0, participants = 0, held_out = 0, patience = 0;
  uint64_t corpus_seed = 0, train_seed = 0;
  double lr = 0, dropout = 0.5;
  bool publish = false, force = false;
  const CLI::Option* held_out_option = nullptr;
  GeneratorTrainFlags generator;
};

void add_options(CLI::App& train, TrainOptions& o) {
  train.add_option("--target", o.target, "weight, balance, strategy or generator")->capture_default_str();
  train.add_option("--dataset", o.dataset, "dataset folder relative to the server's data root");
  train.add_option("--corpus-seed", o.corpus_seed, "simulated corpus seed (without --dataset)");
  train.add_option("--participants", o.participants, "simulated corpus participants (1-13)");
  train.add_option("--epochs", o.epochs, "epochs (server default 100)");
  train.add_option("--batch", o.batch, "mini-batch size");
  train.add_option("--lr", o.lr, "learning rate");
  train.add_option("--augment", o.augment, "augmentation copies per trial (0: none)");
  train.add_option("--dropout", o.dropout, "dropout")->capture_default_str();
  train.add_option("--seed", o.train_seed, "training seed");
  train.add_option("--patience", o.patience, "early stopping patience");
  train.add_option("--split", o.split, "study or participants");
  o.held_out_option = train.add_option("--held-out", o.held_out, "participants held out (--split participants)");
  train.add_option("--architecture", o.architecture, "hierarchical or lstm");
  train.add_flag("--publish", o.publish,
                 "publish the result as the model's next version (it serves only when it passes the promotion gate)");
  train.add_flag("--force", o.force, "with --publish: serve the new version even when the promotion gate refuses");
  o.generator.add_options(train);
}

v1::TrainRequest train_request(const TrainOptions& o) {
  v1::TrainRequest request;
  request.set_target(o.target);
  if (!o.dataset.empty()) {
    request.set_dataset(o.dataset);
  } else {
    request.mutable_simulated()->set_seed(o.corpus_seed);
    request.mutable_simulated()->set_participants(o.participants);
  }
  if (o.target == "generator") {
    v1::GeneratorHyperparameters& g = *request.mutable_generator();
    o.generator.fill(g);
    g.set_epochs(o.epochs);
    g.set_batch_size(o.batch);
    g.set_learning_rate(o.lr);
    g.set_augmentation_factor(o.augment);
    g.set_seed(o.train_seed);
    if (o.held_out_option->count() > 0) g.set_held_out_participants(o.held_out);
  } else {
    auto* h = request.mutable_classifier();
    h->set_epochs(o.epochs);
    h->set_batch_size(o.batch);
    h->set_learning_rate(o.lr);
    h->set_augmentation_factor(o.augment);
    h->set_dropout(o.dropout);
    h->set_seed(o.train_seed);
    h->set_patience(o.patience);
    h->set_split(o.split);
    h->set_held_out_participants(o.held_out);
    h->set_architecture(o.architecture);
  }
  request.set_publish(o.publish);
  request.set_force(o.force);
  return request;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

// What the stream said of the job, for the message after a failed stream.
struct TrainStreamState {
  std::string job, checkpoint;
};

void print_event(const v1::TrainEvent& event, bool generator, TrainStreamState& state) {
  const bool tty = ::isatty(2);
  if (event.has_progress()) {
    std::cerr << (tty ? "\r\033[K" : "") << train_progress_line(event.progress(), generator) << (tty ? "" : "\n")
              << std::flush;
  } else if (event.has_checkpoint() && !event.checkpoint().path().empty()) {
    state.checkpoint = event.checkpoint().path();
  } else if (event.has_started()) {
    state.job = event.started().job_id();
    std::cerr << (tty ? "\n" : "") << "job " << event.started().job_id() << ": " << event.started().model_name() << ", "
              << event.started().trials() << " trials (" << event.started().rejected() << " rejected)\n";
  } else if (event.has_finished()) {
    std::cerr << (tty ? "\n" : "");
    if (event.finished().has_gate()) std::cerr << "promotion gate: " << event.finished().gate().reason() << "\n";
    std::cout << train_finished_json(event.finished()).dump() << "\n";
  } else if (event.has_failed()) {
    std::cerr << (tty ? "\n" : "") << "training failed: " << event.failed().reason() << "\n";
  }
}

// Runs the job's stream to its end; Ctrl-C cancels the call.
int train(const Connection& connection, const TrainOptions& o) {
  const v1::TrainRequest request = train_request(o);
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx, connection.deadline_given() ? 0 : 24 * 3600.0);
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
  TrainStreamState state;
  while (reader->Read(&event)) print_event(event, o.target == "generator", state);
  const grpc::Status s = reader->Finish();
  finished = true;
  watcher.join();
  if (!s.ok() && !state.checkpoint.empty()) {
    std::cerr << "\nthe job's training checkpoint " << state.checkpoint << " (under the model root) is kept: "
              << "continue with --resume-job " << state.job << "\n";
  }
  if (g_interrupted && s.error_code() == grpc::StatusCode::CANCELLED) {
    std::cerr << "\ntraining cancelled; the served model is unchanged\n";
    return kCancelled;
  }
  return report(s);
}

}  // namespace

void add_train_command(CLI::App& app, const Connection& connection, int& result) {
  auto o = std::make_shared<TrainOptions>();
  auto* command = app.add_subcommand("train", "train a classifier or the generator on the server (Ctrl-C cancels)");
  add_options(*command, *o);
  command->callback([o, &connection, &result] { result = train(connection, *o); });
}

}  // namespace motion::client
