// In-process tests of motiond's service: every RPC's success path and bad
// inputs, auth, Train cancellation and the one-job limit, hot reload and a
// failed reload, health, saturation and a metrics scrape.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include "core/classify/promotion_gate.h"
#include "core/generate/generator_model.h"
#include "core/generate/scene_condition.h"
#include "core/generate/wgan_trainer.h"
#include "core/io/model_repository.h"
#include "core/io/version_policy.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/naming/markers.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/convert.h"
#include "server/request_queue_blocker_test_support.h"
#include "server/server.h"
#include "tests/support/classifier_fixtures.h"
#include "tests/support/generator_fixtures.h"
#include "tests/support/loopback_http.h"
#include "tests/support/tracker_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

ClassifierModel fitted_model(Task task = Task::kBalance, uint64_t seed = 3) {
  return testing_support::fitted_classifier(task, seed);
}

v1::Sequence carry_sequence(const SyntheticCarryOptions& o = {}) { return to_sequence(make_synthetic_carry(o)); }

// A small real generator bundle (tests/support/generator_fixtures.h), built once.
const GeneratorModel& test_generator_model() {
  static const GeneratorModel model = testing_support::untrained_generator_model(GanVariant::kWganGp, 5, 1);
  return model;
}

// A deterministic stand-in generator for the plumbing (validation against a schema of its own).
class TestGenerator : public GeneratorBackend {
 public:
  std::string name() const override { return "generator"; }
  int64_t version() const override { return 7; }
  std::vector<LabelSchemaEntry> label_schema() const override {
    return {{"weight", {"heavy", "heaviest"}, ""}, {"balance", {"balanced", "unbalanced"}, ""}};
  }
  int64_t max_frames(double) const override { return 101; }  // 1 s at the synthetic carry's 100 Hz
  std::vector<GeneratedSequence> generate(const GenerationRequest& r) const override {
    std::vector<GeneratedSequence> out;
    for (uint32_t i = 0; i < r.count; ++i) {
      SyntheticCarryOptions o;
      o.seed = r.seed + i;
      o.duration_s = 1;
      out.push_back({make_synthetic_carry(o), 1.0});
    }
    return out;
  }
};

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_server_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "models");
    fs::create_directories(root_ / "data" / "empty");
    publish_model_version(model_dir(), fitted_model().to_checkpoint());
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(root_);
  }

  std::string model_dir() const { return (root_ / "models" / "classifier-balance").string(); }
  std::string generator_dir() const { return (root_ / "models" / "generator-cond").string(); }

  ServerOptions options() const {
    ServerOptions o;
    o.listen = "";  // in-process only
    o.service.model_root = (root_ / "models").string();
    o.service.data_root = (root_ / "data").string();
    o.service.limits.max_frames = 2000;
    o.service.limits.max_sequences = 4;
    o.service.limits.max_count = 8;
    o.service.insecure_admin = true;  // Train and ReloadModels without a token (the auth test sets one)
    return o;
  }

  void start(ServerOptions o) {
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    channel_ = server_->in_process_channel();
    stub_ = v1::MotionService::NewStub(channel_);
  }
  void start() { start(options()); }

  // A Train call's deadline only guards against a hang: under ASan a tiny
  // generator training takes up to about 90 s on the 2-core machine.
  static constexpr double kTrainDeadlineSeconds = 300;
  static void deadline(grpc::ClientContext& ctx, double s = 20) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(s * 1000)));
  }

  grpc::Status classify(const v1::ClassifyRequest& request, v1::ClassifyResponse* response = nullptr) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ClassifyResponse unused;
    return stub_->Classify(&ctx, request, response ? response : &unused);
  }
  grpc::Status generate(const v1::GenerateRequest& request, v1::GenerateResponse* response = nullptr) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::GenerateResponse unused;
    return stub_->Generate(&ctx, request, response ? response : &unused);
  }
  v1::ListModelsResponse list() {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ListModelsResponse r;
    EXPECT_TRUE(stub_->ListModels(&ctx, {}, &r).ok());
    return r;
  }
  grpc::Status reload(v1::ReloadModelsResponse* response, const std::string& token = "") {
    grpc::ClientContext ctx;
    deadline(ctx);
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    return stub_->ReloadModels(&ctx, {}, response);
  }
  // Runs a Train call to the end; returns its status and events.
  grpc::Status train(const v1::TrainRequest& request, std::vector<v1::TrainEvent>* events = nullptr,
                     const std::string& token = "") {
    grpc::ClientContext ctx;
    deadline(ctx, kTrainDeadlineSeconds);
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    auto reader = stub_->Train(&ctx, request);
    v1::TrainEvent e;
    while (reader->Read(&e))
      if (events) events->push_back(e);
    return reader->Finish();
  }
  grpc::health::v1::HealthCheckResponse::ServingStatus health(const std::string& service = "") {
    auto stub = grpc::health::v1::Health::NewStub(channel_);
    grpc::ClientContext ctx;
    deadline(ctx);
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    EXPECT_TRUE(stub->Check(&ctx, req, &resp).ok());
    return resp.status();
  }

  grpc::Status update_versions(const v1::UpdateModelVersionsRequest& request,
                               v1::UpdateModelVersionsResponse* response = nullptr, const std::string& token = "") {
    grpc::ClientContext ctx;
    deadline(ctx);
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    v1::UpdateModelVersionsResponse unused;
    return stub_->UpdateModelVersions(&ctx, request, response ? response : &unused);
  }
  // The version of classifier-balance that answers a Classify asking for `version` (0: none).
  int64_t classified_by(const v1::ModelVersion& version = {}) {
    v1::ClassifyRequest request;
    *request.add_sequences() = carry_sequence();
    *request.mutable_version() = version;
    v1::ClassifyResponse response;
    const grpc::Status s = classify(request, &response);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return s.ok() ? response.results(0).results(0).model_version() : 0;
  }
  void write_reference(const std::string& json) const {
    std::ofstream(fs::path(model_dir()) / kReferenceFileName) << json;
  }

  static v1::TrainRequest tiny_train(uint32_t epochs = 1) {
    v1::TrainRequest r;
    r.set_target("balance");
    r.mutable_simulated()->set_seed(5);
    r.mutable_simulated()->set_participants(2);
    r.mutable_classifier()->set_epochs(epochs);
    r.mutable_classifier()->set_split("participants");
    r.mutable_classifier()->set_held_out_participants(1);
    r.mutable_classifier()->set_batch_size(32);
    return r;
  }

  static void expect_status(const grpc::Status& s, grpc::StatusCode code, const std::string& text) {
    EXPECT_EQ(s.error_code(), code) << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr(text));
  }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

// ---------------------------------------------------------------- Classify

TEST_F(ServerTest, ClassifiesRawTrialsAndWindowsWithTheServedModel) {
  start();
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  request.mutable_sequences(0)->set_id("carry-1");
  v1::ClassifyResponse response;
  ASSERT_TRUE(classify(request, &response).ok());
  ASSERT_EQ(response.results_size(), 1);
  EXPECT_EQ(response.results(0).id(), "carry-1");
  ASSERT_EQ(response.results(0).results_size(), 1);
  const v1::TaskResult& r = response.results(0).results(0);
  EXPECT_EQ(r.task(), "balance");
  EXPECT_EQ(r.model_name(), "classifier-balance");
  EXPECT_EQ(r.model_version(), 1);
  ASSERT_EQ(r.classes_size(), 2);
  EXPECT_NEAR(r.probabilities(0) + r.probabilities(1), 1.0, 1e-6);
  const Classification expected = fitted_model().classify_trial(make_synthetic_carry());
  EXPECT_EQ(r.label(), expected.label);
  EXPECT_NEAR(r.probabilities(0), expected.probabilities[0], 1e-5);

  // The same carry as an already-sampled 32-frame window.
  const ClassifierModel model = fitted_model();
  const PreparedSequence p = prepare_for_classification(make_synthetic_carry(), model.preprocessing);
  v1::ClassifyRequest windows;
  windows.set_input_kind(v1::INPUT_KIND_SAMPLED_WINDOW);
  windows.add_tasks("balance");
  *windows.add_sequences() = to_sequence(p.sampled);
  v1::ClassifyResponse wr;
  ASSERT_TRUE(classify(windows, &wr).ok());
  EXPECT_NEAR(wr.results(0).results(0).probabilities(0), expected.probabilities[0], 1e-5);
}

TEST_F(ServerTest, ClassifyMapsLabMarkerNamesThroughTheRequestsAliases) {
  start();
  v1::ClassifyRequest canonical;
  *canonical.add_sequences() = carry_sequence();
  v1::ClassifyResponse expected;
  ASSERT_TRUE(classify(canonical, &expected).ok());

  // The lab calls the right hand "RHAND" and prefixes the subject.
  v1::ClassifyRequest lab = canonical;
  v1::Sequence& s = *lab.mutable_sequences(0);
  ASSERT_EQ(s.marker_names_size(), kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) s.set_marker_names(i, "P07:" + s.marker_names(i));
  const auto rhnd = std::find(kMarkerNames.begin(), kMarkerNames.end(), "RHND") - kMarkerNames.begin();
  s.set_marker_names(static_cast<int>(rhnd), "P07:RHAND");
  expect_status(classify(lab), grpc::StatusCode::INVALID_ARGUMENT, "RHND");

  (*lab.mutable_marker_aliases())["RHAND"] = "RHND";
  v1::ClassifyResponse mapped;
  ASSERT_TRUE(classify(lab, &mapped).ok());
  EXPECT_EQ(mapped.results(0).results(0).label(), expected.results(0).results(0).label());
  EXPECT_NEAR(mapped.results(0).results(0).probabilities(0), expected.results(0).results(0).probabilities(0), 1e-6);

  // Plug-in Gait's finger marker stands in for the hand with no alias at all.
  v1::ClassifyRequest plug_in_gait = canonical;
  plug_in_gait.mutable_sequences(0)->set_marker_names(static_cast<int>(rhnd), "P07:RFIN");
  v1::ClassifyResponse from_finger;
  ASSERT_TRUE(classify(plug_in_gait, &from_finger).ok());
  EXPECT_EQ(from_finger.SerializeAsString(), expected.SerializeAsString());

  (*lab.mutable_marker_aliases())["RHAND"] = "FINGER";
  expect_status(classify(lab), grpc::StatusCode::INVALID_ARGUMENT,
                "marker_aliases['RHAND']: 'FINGER' is not one of the canonical 16");
}

TEST_F(ServerTest, ClassifyTakesTrackerPointSetsAndIrregularTimes) {
  start();
  const Trial markers = make_synthetic_carry();
  v1::ClassifyRequest request;
  v1::Sequence& tracker = *request.add_sequences();
  tracker = to_sequence(testing_support::kinect_joints_from_markers(markers));
  tracker.set_point_set("kinect-v2");
  tracker.clear_marker_names();  // the set's 25 joints and BOWL, in order
  v1::ClassifyResponse response;
  ASSERT_TRUE(classify(request, &response).ok());
  ASSERT_EQ(response.results(0).results_size(), 1);
  const double sum = response.results(0).results(0).probabilities(0) + response.results(0).results(0).probabilities(1);
  EXPECT_NEAR(sum, 1.0, 1e-6);

  // Irregular times: jitter of +-4 ms around 119.88 Hz, resampled to it.
  v1::ClassifyRequest jittered;
  *jittered.add_sequences() = carry_sequence();
  for (uint32_t f = 0; f < jittered.sequences(0).frames(); ++f)
    jittered.mutable_sequences(0)->add_timestamps_s(f / 119.88 + (f % 2 ? 0.004 : -0.004));
  v1::ClassifyResponse from_jitter, uniform;
  ASSERT_TRUE(classify(jittered, &from_jitter).ok());
  v1::ClassifyRequest plain;
  *plain.add_sequences() = carry_sequence();
  ASSERT_TRUE(classify(plain, &uniform).ok());
  EXPECT_EQ(from_jitter.results(0).results(0).label(), uniform.results(0).results(0).label());

  // Malformed point sets and times: INVALID_ARGUMENT naming the field.
  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  v1::ClassifyRequest bad = request;
  bad.mutable_sequences(0)->set_point_set("openpose");
  expect_status(classify(bad), invalid, "sequences[0].point_set: unknown point set 'openpose'");
  bad = request;
  for (const std::string& name : point_set_names(PointSet::kKinectV2)) bad.mutable_sequences(0)->add_marker_names(name);
  bad.mutable_sequences(0)->set_marker_names(3, "Skull");
  expect_status(classify(bad), invalid, "sequences[0].marker_names[3]: 'Skull' is not a point of kinect-v2");
  bad = jittered;
  bad.mutable_sequences(0)->set_timestamps_s(5, 0.0);
  expect_status(classify(bad), invalid, "sequences[0].timestamps_s[5]: not after");
  bad = jittered;
  bad.mutable_sequences(0)->add_timestamps_s(1e9);
  expect_status(classify(bad), invalid, "sequences[0].timestamps_s: ");
}

TEST_F(ServerTest, ATrackersSequencesTakeTheModelOfTheirPointSet) {
  ClassifierModel kinect = fitted_model(Task::kBalance, 11);
  kinect.preprocessing.point_set = PointSet::kKinectV2;
  publish_model_version((root_ / "models" / "classifier-balance-kinect-v2").string(), kinect.to_checkpoint());
  start();
  const Trial markers = make_synthetic_carry();
  const auto model_of = [&](const v1::Sequence& s) {
    v1::ClassifyRequest request;
    *request.add_sequences() = s;
    v1::ClassifyResponse response;
    const grpc::Status status = classify(request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return status.ok() ? response.results(0).results(0).model_name() : std::string();
  };
  v1::Sequence tracker = to_sequence(testing_support::kinect_joints_from_markers(markers));
  tracker.set_point_set("kinect-v2");
  tracker.clear_marker_names();
  EXPECT_EQ(model_of(tracker), "classifier-balance-kinect-v2");
  EXPECT_EQ(model_of(to_sequence(markers)), "classifier-balance");  // a tracker's model never answers markers
  // A joint that jumps more than 1 m for one frame and back is a spike (sample_spikes.h): removed and filled,
  // here on every other frame through the carry, so that every sampled frame would see one.
  const auto balanced_p = [&](const v1::Sequence& s) {
    v1::ClassifyRequest request;
    *request.add_sequences() = s;
    v1::ClassifyResponse response;
    EXPECT_TRUE(classify(request, &response).ok());
    return response.results(0).results(0).probabilities(0);
  };
  const auto moved = [&](float by) {
    v1::Sequence s = tracker;
    const int hand = 7;  // HandLeft, in Kinect's order
    for (uint32_t f = 1; f + 1 < s.frames(); f += 2)
      s.set_positions(static_cast<int>((f * 26 + hand) * 3), s.positions(static_cast<int>((f * 26 + hand) * 3)) + by);
    return s;
  };
  // Removed, the 1.2 m spikes move the answer less than a 3 cm shift of the same frames does (no spike: it counts).
  const double base = balanced_p(tracker);
  const double spiked = std::abs(balanced_p(moved(1.2f)) - base), shifted = std::abs(balanced_p(moved(0.03f)) - base);
  EXPECT_GT(shifted, 0.0);
  EXPECT_LT(spiked, shifted) << "1.2 m spikes: " << spiked << ", 3 cm: " << shifted;
  // One that jumps and stays (the tracker took another person or object) is refused, naming the joint.
  v1::ClassifyRequest stays;
  *stays.add_sequences() = tracker;
  v1::Sequence& s = *stays.mutable_sequences(0);
  for (uint32_t f = s.frames() / 2; f < s.frames(); ++f)
    s.set_positions(static_cast<int>((f * 26 + 7) * 3), s.positions(static_cast<int>((f * 26 + 7) * 3)) + 1.5f);
  expect_status(classify(stays), grpc::StatusCode::INVALID_ARGUMENT,
                "sequences[0].positions: joint 'HandLeft' moves 1.5");
  // MediaPipe has no model of its own: the markers' model reads its virtual markers.
  v1::Sequence pose = to_sequence(testing_support::mediapipe_landmarks_from_markers(markers));
  pose.set_point_set("mediapipe-pose");
  pose.clear_marker_names();
  EXPECT_EQ(model_of(pose), "classifier-balance");

  // Without a markers' model, markers have no classifier; the tracker's still serves its set.
  fs::remove_all(model_dir());
  v1::ReloadModelsResponse reloaded;
  grpc::ClientContext ctx;
  deadline(ctx);
  ASSERT_TRUE(stub_->ReloadModels(&ctx, {}, &reloaded).ok());
  v1::ClassifyRequest plain;
  *plain.add_sequences() = to_sequence(markers);
  expect_status(classify(plain), grpc::StatusCode::FAILED_PRECONDITION, "no classifier model is loaded");
  EXPECT_EQ(model_of(tracker), "classifier-balance-kinect-v2");
}

TEST_F(ServerTest, ClassifyRejectsBadInputNamingTheFieldAndLimit) {
  start();
  const auto with = [](const std::function<void(v1::Sequence&)>& change) {
    v1::ClassifyRequest r;
    *r.add_sequences() = carry_sequence();
    change(*r.mutable_sequences(0));
    return r;
  };
  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  expect_status(classify(with([](v1::Sequence& s) { s.mutable_positions()->RemoveLast(); })), invalid,
                "sequences[0].positions");
  expect_status(classify(with([](v1::Sequence& s) { s.set_frame_rate_hz(0); })), invalid, "sequences[0].frame_rate_hz");
  expect_status(classify(with([](v1::Sequence& s) { s.set_frame_rate_hz(NAN); })), invalid, "frame_rate_hz");
  SyntheticCarryOptions longer;
  longer.duration_s = 2001 / longer.rate_hz;
  v1::ClassifyRequest too_long;
  *too_long.add_sequences() = carry_sequence(longer);
  expect_status(classify(too_long), invalid, "limit of 2000");
  // A name that maps nowhere is ignored; the canonical marker it replaced is then missing.
  expect_status(classify(with([](v1::Sequence& s) { s.set_marker_names(3, "NOSE"); })), invalid,
                std::string(kMarkerNames[3]));
  expect_status(classify(with([](v1::Sequence& s) { s.set_marker_names(3, ""); })), invalid,
                "sequences[0].marker_names[3]: empty marker name");
  expect_status(classify(with([](v1::Sequence& s) {
                  for (const auto& n : kMarkerNames) s.add_marker_names(std::string(n));
                  s.set_marker_names(1, "LFHD");
                })),
                invalid, "listed twice");
  expect_status(classify(with([](v1::Sequence& s) { s.set_positions(5, INFINITY); })), invalid, "positions[5]");
  v1::ClassifyRequest unknown_task = with([](v1::Sequence&) {});
  unknown_task.add_tasks("colour");
  expect_status(classify(unknown_task), invalid, "tasks[0]: unknown task 'colour'");
  v1::ClassifyRequest no_model = with([](v1::Sequence&) {});
  no_model.add_tasks("weight");
  expect_status(classify(no_model), grpc::StatusCode::FAILED_PRECONDITION, "no classifier model is loaded for task");
  expect_status(classify(v1::ClassifyRequest{}), invalid, "at least one sequence");
  v1::ClassifyRequest many;
  for (int i = 0; i < 5; ++i) *many.add_sequences() = carry_sequence();
  expect_status(classify(many), invalid, "limit of 4");

  // Content the preprocessing rejects.
  SyntheticCarryOptions still;
  still.bowl_end = still.bowl_start;
  still.lift_m = 0;
  v1::ClassifyRequest no_motion;
  *no_motion.add_sequences() = carry_sequence(still);
  expect_status(classify(no_motion), grpc::StatusCode::FAILED_PRECONDITION, "no motion window");
  Trial without_bowl = make_synthetic_carry();
  Trial cut =
      Trial::empty({kMarkerNames.begin(), kMarkerNames.end() - 1}, without_bowl.frames, without_bowl.frame_rate_hz);
  for (int64_t f = 0; f < cut.frames; ++f)
    for (int64_t m = 0; m < cut.markers(); ++m)
      for (int a = 0; a < 3; ++a) cut.at(f, m, a) = without_bowl.at(f, m, a);
  v1::ClassifyRequest missing;
  *missing.add_sequences() = to_sequence(cut);
  expect_status(classify(missing), invalid, "BOWL");

  v1::ClassifyRequest bad_window = with([](v1::Sequence&) {});
  bad_window.set_input_kind(v1::INPUT_KIND_SAMPLED_WINDOW);
  expect_status(classify(bad_window), invalid, "exactly 32 frames");
}

// ---------------------------------------------------------------- Generate

TEST_F(ServerTest, GenerateValidatesAndNeedsAGenerator) {
  start();
  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavy";
  (*r.mutable_labels())["balance"] = "balanced";
  r.set_seed(42);
  r.set_count(2);
  expect_status(generate(r), grpc::StatusCode::FAILED_PRECONDITION, "no generator model is loaded");

  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  v1::GenerateRequest bad = r;
  bad.set_count(0);
  expect_status(generate(bad), invalid, "count");
  bad.set_count(9);
  expect_status(generate(bad), invalid, "limit of 8");
  bad = r;
  (*bad.mutable_labels())["colour"] = "red";
  expect_status(generate(bad), invalid, "unknown label 'colour'");
  bad = r;
  (*bad.mutable_labels())["weight"] = "light";
  expect_status(generate(bad), invalid, "labels[weight]: unknown value 'light'");
  bad = r;
  bad.set_output_frame_rate_hz(-1);
  expect_status(generate(bad), invalid, "output_frame_rate_hz");
  bad = r;
  bad.mutable_placement()->set_facing_rad(INFINITY);
  expect_status(generate(bad), invalid, "placement");
  for (const double t : {-1.0, 0.05, 11.0, static_cast<double>(NAN)}) {
    bad = r;
    bad.set_truncation(t);
    expect_status(generate(bad), invalid, "truncation: must be 0 (no truncation) or in [0.1, 10]");
  }

  // With a generator plugged in: validated against its schema, deterministic.
  server_->models().set_generator(std::make_shared<TestGenerator>());
  v1::GenerateResponse a, b;
  ASSERT_TRUE(generate(r, &a).ok());
  ASSERT_TRUE(generate(r, &b).ok());
  EXPECT_EQ(a.sequences_size(), 2);
  EXPECT_EQ(a.model_version(), 7);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  bad = r;
  (*bad.mutable_labels())["weight"] = "heavier";  // in the vocabulary, not in this generator's schema
  expect_status(generate(bad), invalid, "does not know 'heavier'");
  bad = r;
  bad.mutable_labels()->erase("balance");
  expect_status(generate(bad), invalid, "'balance' is required");
  const v1::ListModelsResponse models = list();
  ASSERT_EQ(models.models_size(), 2);
  EXPECT_EQ(models.models(1).kind(), "generator");
  EXPECT_EQ(models.models(1).labels_size(), 2);
}

TEST_F(ServerTest, GeneratorServesWithItsDefaultTruncationAndListsItsPublishedEvaluation) {
  GeneratorModel model = test_generator_model();
  model.default_truncation = 0.5;
  model.provenance["eval_fid_test"] = "12.5";
  model.provenance["eval_real_accuracy"] = "0.577";
  model.provenance["eval_broken"] = "n/a";
  publish_model_version(generator_dir(), model.to_checkpoint());
  start();
  const v1::ListModelsResponse models = list();
  const v1::ModelInfo* info = nullptr;
  for (const auto& m : models.models()) {
    if (m.name() == "generator-cond") info = &m;
  }
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->provenance().at("truncation"), "0.5");
  // Its published evaluation, as metrics (a value that is no number stays provenance only).
  EXPECT_EQ(info->metrics().at("fid_test"), 12.5);
  EXPECT_EQ(info->metrics().at("real_accuracy"), 0.577);
  EXPECT_EQ(info->metrics().count("broken"), 0u);
  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavy";
  (*r.mutable_labels())["balance"] = "balanced";
  r.set_seed(42);
  r.set_count(2);
  v1::GenerateResponse by_default, explicit_half, none;
  ASSERT_TRUE(generate(r, &by_default).ok());
  r.set_truncation(0.5);
  ASSERT_TRUE(generate(r, &explicit_half).ok());
  r.set_truncation(0);
  ASSERT_TRUE(generate(r, &none).ok());
  EXPECT_EQ(by_default.SerializeAsString(), explicit_half.SerializeAsString());
  EXPECT_NE(none.sequences(0).positions(0), by_default.sequences(0).positions(0));
}

// The model `name` in a ListModels answer, or nullptr.
const v1::ModelInfo* listed(const v1::ListModelsResponse& models, const std::string& name) {
  for (const auto& m : models.models())
    if (m.name() == name) return &m;
  return nullptr;
}

// A label with a default is listed with it, and a request may leave it out: it gets the default's motions.
TEST_F(ServerTest, ALabelWithADefaultIsListedWithItAndMayBeLeftOut) {
  GeneratorModel model = test_generator_model();
  model.set_label_defaults(ConditionSchema(
      {{"weight", {"heavy", "heavier", "heaviest"}, ""}, {"balance", {"balanced", "unbalanced"}, "unbalanced"}}));
  publish_model_version(generator_dir(), model.to_checkpoint());
  start();
  const v1::ListModelsResponse models = list();
  const v1::ModelInfo* info = listed(models, "generator-cond");
  ASSERT_NE(info, nullptr);
  ASSERT_EQ(info->labels_size(), 2);
  EXPECT_EQ(info->labels(0).default_value(), "");
  EXPECT_EQ(info->labels(1).default_value(), "unbalanced");
  v1::GenerateRequest left_out;
  (*left_out.mutable_labels())["weight"] = "heavier";
  left_out.set_seed(9);
  left_out.set_count(1);
  v1::GenerateRequest given = left_out;
  (*given.mutable_labels())["balance"] = "unbalanced";
  v1::GenerateResponse a, b;
  const grpc::Status made = generate(left_out, &a);
  ASSERT_TRUE(made.ok()) << made.error_message();
  ASSERT_TRUE(generate(given, &b).ok());
  EXPECT_EQ(a.sequences(0).SerializeAsString(), b.sequences(0).SerializeAsString());
  v1::GenerateRequest no_weight;
  (*no_weight.mutable_labels())["balance"] = "balanced";
  no_weight.set_count(1);
  const grpc::Status refused = generate(no_weight);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), ::testing::HasSubstr("weight"));
}

TEST_F(ServerTest, GeneratesWithTheGeneratorModelFromTheModelRoot) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  start();
  // Listed with its schema.
  const v1::ListModelsResponse models = list();
  const v1::ModelInfo* info = listed(models, "generator-cond");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->kind(), "generator");
  EXPECT_EQ(info->version(), 1);
  EXPECT_EQ(info->state(), v1::MODEL_STATE_AVAILABLE);
  ASSERT_EQ(info->labels_size(), 2);
  EXPECT_EQ(info->labels(0).name(), "weight");
  EXPECT_THAT(std::vector<std::string>(info->labels(0).values().begin(), info->labels(0).values().end()),
              ::testing::ElementsAre("heavy", "heavier", "heaviest"));
  EXPECT_EQ(info->labels(1).name(), "balance");
  EXPECT_EQ(info->provenance().at("corpus"), "test");

  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavier";
  (*r.mutable_labels())["balance"] = "unbalanced";
  r.set_seed(42);
  r.set_count(2);
  v1::GenerateResponse a, b;
  ASSERT_TRUE(generate(r, &a).ok());
  ASSERT_TRUE(generate(r, &b).ok());
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());  // same request, same version: same bytes
  EXPECT_EQ(a.model_name(), "generator-cond");
  EXPECT_EQ(a.model_version(), 1);
  ASSERT_EQ(a.sequences_size(), 2);
  ASSERT_EQ(a.durations_s_size(), 2);
  EXPECT_NE(a.sequences(0).positions(0), a.sequences(1).positions(0));
  const v1::Sequence& native = a.sequences(0);
  const double duration = a.durations_s(0);
  EXPECT_GT(duration, 0);
  EXPECT_EQ(native.frames(), 32u);
  EXPECT_EQ(native.marker_names_size(), kMarkerCount);
  EXPECT_NEAR(native.frame_rate_hz(), 31.0 / duration, 1e-9);
  ASSERT_EQ(native.positions_size(), 32 * kMarkerCount * 3);
  for (float v : native.positions()) ASSERT_TRUE(std::isfinite(v));
  const int bowl = kMarkerCount - 1;  // BOWL is the last canonical marker
  ASSERT_EQ(native.marker_names(bowl), "BOWL");
  EXPECT_LT(std::abs(native.positions(bowl * 3 + 2)), 20.0f);  // metres, not millimetres

  // Real-time playback at the requested rate over the generated duration.
  v1::GenerateRequest rt = r;
  rt.set_output_frame_rate_hz(100);
  v1::GenerateResponse played;
  ASSERT_TRUE(generate(rt, &played).ok());
  EXPECT_DOUBLE_EQ(played.sequences(0).frame_rate_hz(), 100.0);
  EXPECT_DOUBLE_EQ(played.durations_s(0), duration);
  EXPECT_EQ(played.sequences(0).frames(), static_cast<uint32_t>(std::floor(duration * 100)) + 1);

  // Placement: the bowl's first sample at (x, y), turned by facing about it, heights unchanged.
  v1::GenerateRequest placed = r;
  placed.mutable_placement()->set_bowl_start_x_m(1.5);
  placed.mutable_placement()->set_bowl_start_y_m(-2.0);
  placed.mutable_placement()->set_facing_rad(M_PI / 2);
  v1::GenerateResponse p;
  ASSERT_TRUE(generate(placed, &p).ok());
  const v1::Sequence& moved = p.sequences(0);
  EXPECT_NEAR(moved.positions(bowl * 3 + 0), 1.5, 1e-5);
  EXPECT_NEAR(moved.positions(bowl * 3 + 1), -2.0, 1e-5);
  const double bx = native.positions(bowl * 3 + 0), by = native.positions(bowl * 3 + 1);
  for (int i = 0; i < native.positions_size(); i += 3) {
    const double dx = native.positions(i) - bx, dy = native.positions(i + 1) - by;
    ASSERT_NEAR(moved.positions(i), 1.5 - dy, 1e-4) << i;  // R(90 deg): (dx, dy) -> (-dy, dx)
    ASSERT_NEAR(moved.positions(i + 1), -2.0 + dx, 1e-4) << i;
    ASSERT_EQ(moved.positions(i + 2), native.positions(i + 2)) << i;
  }

  // Labels validated against the model's schema.
  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  v1::GenerateRequest bad = r;
  (*bad.mutable_labels())["weight"] = "light";
  expect_status(generate(bad), invalid, "labels[weight]: unknown value 'light' (heavy, heavier, heaviest)");
  bad = r;
  (*bad.mutable_labels())["size"] = "M";
  expect_status(generate(bad), invalid, "not conditioned on 'size'");
  bad = r;
  bad.mutable_labels()->erase("balance");
  expect_status(generate(bad), invalid, "'balance' is required by generator generator-cond (balanced, unbalanced)");
  bad = r;
  bad.set_model("generator-other");
  expect_status(generate(bad), grpc::StatusCode::NOT_FOUND, "no generator named 'generator-other'");
  bad = r;
  bad.set_model("generator-cond");
  EXPECT_TRUE(generate(bad).ok());
  EXPECT_THAT(server_->metrics().serialize(), HasSubstr("motion_generated_sequences_total 10"));

  // Latent truncation: the model's default (listed) unless the request sets one; deterministic too.
  EXPECT_EQ(info->provenance().at("truncation"), "0");
  v1::GenerateRequest truncated = r;
  truncated.set_truncation(0.5);
  v1::GenerateResponse t1, t2, none;
  ASSERT_TRUE(generate(truncated, &t1).ok());
  ASSERT_TRUE(generate(truncated, &t2).ok());
  EXPECT_EQ(t1.SerializeAsString(), t2.SerializeAsString());
  EXPECT_NE(t1.sequences(0).positions(0), a.sequences(0).positions(0));
  truncated.set_truncation(0);  // explicitly none: this model's default
  ASSERT_TRUE(generate(truncated, &none).ok());
  EXPECT_EQ(none.SerializeAsString(), a.SerializeAsString());

  // A corrupt new version keeps version 1 serving.
  fs::create_directories(fs::path(generator_dir()) / "2");
  std::ofstream(fs::path(generator_dir()) / "2" / "model.ckpt") << "MOTNCKPT but not really a checkpoint";
  v1::ReloadModelsResponse reloaded;
  ASSERT_TRUE(reload(&reloaded).ok());
  bool reported = false;
  for (const auto& m : reloaded.models()) {
    if (m.name() != "generator-cond") continue;
    reported = true;
    EXPECT_FALSE(m.ok());
    EXPECT_EQ(m.version(), 1);
    EXPECT_THAT(m.error(), HasSubstr("version 2 failed to load"));
  }
  EXPECT_TRUE(reported);
  v1::GenerateResponse again;
  ASSERT_TRUE(generate(r, &again).ok());
  EXPECT_EQ(again.SerializeAsString(), a.SerializeAsString());
}

// ---------------------------------------------------------------- Models, health, reload

TEST_F(ServerTest, ListModelsHealthAndReloadKeepingTheOldVersionOnFailure) {
  start();
  EXPECT_EQ(health(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(health("motion.v1.MotionService"), grpc::health::v1::HealthCheckResponse::SERVING);
  v1::ListModelsResponse models = list();
  ASSERT_EQ(models.models_size(), 1);
  EXPECT_EQ(models.models(0).name(), "classifier-balance");
  EXPECT_EQ(models.models(0).version(), 1);
  EXPECT_EQ(models.models(0).task(), "balance");
  EXPECT_EQ(models.models(0).state(), v1::MODEL_STATE_AVAILABLE);
  EXPECT_EQ(models.models(0).provenance().at("corpus"), "test");
  EXPECT_DOUBLE_EQ(models.models(0).metrics().at("validation_accuracy"), 0.5);

  // An in-flight request's snapshot survives a swap.
  const auto snapshot = server_->models().classifier(Task::kBalance);

  publish_model_version(model_dir(), fitted_model(Task::kBalance, 9).to_checkpoint());
  v1::ReloadModelsResponse reloaded;
  ASSERT_TRUE(reload(&reloaded).ok());
  ASSERT_EQ(reloaded.models_size(), 1);
  EXPECT_TRUE(reloaded.models(0).ok());
  EXPECT_EQ(reloaded.models(0).previous_version(), 1);
  EXPECT_EQ(reloaded.models(0).version(), 2);
  EXPECT_EQ(snapshot->version, 1);
  EXPECT_NO_THROW(snapshot->model->classify_trial(make_synthetic_carry()));

  // A corrupt version 3: the reload reports why and version 2 keeps serving.
  fs::create_directories(fs::path(model_dir()) / "3");
  std::ofstream(fs::path(model_dir()) / "3" / "model.ckpt") << "MOTNCKPT but not really a checkpoint";
  ASSERT_TRUE(reload(&reloaded).ok());
  ASSERT_EQ(reloaded.models_size(), 1);
  EXPECT_FALSE(reloaded.models(0).ok());
  EXPECT_EQ(reloaded.models(0).version(), 2);
  EXPECT_THAT(reloaded.models(0).error(), HasSubstr("version 3 failed to load"));
  models = list();
  EXPECT_EQ(models.models(0).version(), 2);
  EXPECT_THAT(models.models(0).error(), HasSubstr("version 3"));
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  v1::ClassifyResponse response;
  ASSERT_TRUE(classify(request, &response).ok());
  EXPECT_EQ(response.results(0).results(0).model_version(), 2);
  EXPECT_EQ(server_->reload().front().ok, false);  // SIGHUP path
}

TEST_F(ServerTest, HealthIsNotServingWithoutModels) {
  fs::remove_all(model_dir());
  start();
  EXPECT_EQ(health(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  expect_status(classify(request), grpc::StatusCode::FAILED_PRECONDITION, "no classifier model is loaded");
  publish_model_version(model_dir(), fitted_model().to_checkpoint());
  server_->reload();
  EXPECT_EQ(health(), grpc::health::v1::HealthCheckResponse::SERVING);
}

// ---------------------------------------------------------------- Auth

TEST_F(ServerTest, TrainAndReloadNeedTheBearerToken) {
  ServerOptions o = options();
  o.service.auth_token = "s3cret";
  start(o);
  v1::ReloadModelsResponse r;
  expect_status(reload(&r), grpc::StatusCode::UNAUTHENTICATED, "authorization");
  expect_status(reload(&r, "wrong"), grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token");
  EXPECT_TRUE(reload(&r, "s3cret").ok());
  expect_status(train(tiny_train()), grpc::StatusCode::UNAUTHENTICATED, "authorization");
  v1::TrainRequest bad = tiny_train();
  bad.set_target("colour");  // authenticated first, then validated
  expect_status(train(bad, nullptr, "s3cret"), grpc::StatusCode::INVALID_ARGUMENT, "target");
  v1::ClassifyRequest request;  // other methods need no token
  *request.add_sequences() = carry_sequence();
  EXPECT_TRUE(classify(request).ok());
}

// ---------------------------------------------------------------- Train

TEST_F(ServerTest, TrainRejectsBadRequests) {
  start();
  const auto invalid = grpc::StatusCode::INVALID_ARGUMENT;
  v1::TrainRequest r = tiny_train();
  r.set_target("colour");
  expect_status(train(r), invalid, "unknown target 'colour'");
  r = tiny_train();
  r.set_target("generator");
  r.mutable_generator()->set_variant("gan");
  expect_status(train(r), invalid, "generator.variant");
  r.mutable_generator()->set_variant("");
  r.mutable_generator()->set_held_out_participants(2);  // the corpus has 2
  expect_status(train(r), invalid, "generator.held_out_participants: 2 must be fewer");
  r.mutable_generator()->set_held_out_participants(0);
  r.mutable_generator()->set_resume_job("train-0");
  expect_status(train(r), grpc::StatusCode::NOT_FOUND, "generator.resume_job");
  r = tiny_train();
  r.mutable_classifier()->set_epochs(20000);
  expect_status(train(r), invalid, "classifier.epochs");
  r = tiny_train();
  r.mutable_classifier()->set_learning_rate(-1);
  expect_status(train(r), invalid, "classifier.learning_rate");
  r = tiny_train();
  r.mutable_classifier()->set_augmentation_factor(100);
  expect_status(train(r), invalid, "classifier.augmentation_factor");
  r = tiny_train();
  r.mutable_classifier()->set_dropout(2);
  expect_status(train(r), invalid, "classifier.dropout");
  r = tiny_train();
  r.mutable_classifier()->set_split("random");
  expect_status(train(r), invalid, "classifier.split");
  r = tiny_train();
  r.mutable_classifier()->set_held_out_participants(2);
  expect_status(train(r), invalid, "held_out_participants");
  r = tiny_train();
  r.set_dataset("/etc");
  expect_status(train(r), grpc::StatusCode::PERMISSION_DENIED, "absolute");
  r.set_dataset("../models");
  expect_status(train(r), grpc::StatusCode::PERMISSION_DENIED, "outside the data root");
  r.set_dataset("nope");
  expect_status(train(r), grpc::StatusCode::NOT_FOUND, "not a folder");
  r.set_dataset("empty");  // no manifest.csv
  std::vector<v1::TrainEvent> events;
  expect_status(train(r, &events), grpc::StatusCode::FAILED_PRECONDITION, "manifest");
  ASSERT_FALSE(events.empty());
  EXPECT_TRUE(events.back().has_failed());
}

TEST_F(ServerTest, TrainStreamsProgressAndPublishesANewVersion) {
  write_reference(R"({"simulated": {"seed": 6174, "participants": 1}, "tolerance": 1})");  // any version passes
  start();
  v1::TrainRequest r = tiny_train();
  r.set_publish(true);
  std::vector<v1::TrainEvent> events;
  const grpc::Status s = train(r, &events);
  ASSERT_TRUE(s.ok()) << s.error_message();
  bool data = false, started = false, epoch = false;
  for (const auto& e : events) {
    data = data || (e.has_progress() && e.progress().phase() == "data");
    started = started || e.has_started();
    epoch = epoch || (e.has_progress() && e.progress().phase() == "train" && e.progress().epoch() == 1);
  }
  EXPECT_TRUE(data && started && epoch);
  ASSERT_TRUE(events.back().has_finished());
  EXPECT_TRUE(events.back().finished().published());
  EXPECT_EQ(events.back().finished().version(), 2);
  const v1::PromotionGate& gate = events.back().finished().gate();
  EXPECT_TRUE(gate.passed());
  EXPECT_FALSE(gate.forced());
  EXPECT_EQ(gate.serving_version(), 1);
  EXPECT_GE(gate.candidate_accuracy(), 0);
  EXPECT_GE(gate.serving_accuracy(), 0);
  EXPECT_EQ(gate.reference(), "simulated corpus seed 6174 (1 participants)");
  EXPECT_THAT(gate.reason(), HasSubstr("passed: reference accuracy"));
  EXPECT_TRUE(fs::exists(fs::path(model_dir()) / "2" / "model.ckpt"));
  EXPECT_TRUE(fs::exists(fs::path(model_dir()) / "2" / "training.log"));
  EXPECT_EQ(list().models(0).version(), 2);
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  v1::ClassifyResponse response;
  ASSERT_TRUE(classify(request, &response).ok());
  EXPECT_EQ(response.results(0).results(0).model_version(), 2);
  const std::string metrics = server_->metrics().serialize();
  EXPECT_THAT(metrics, HasSubstr("motion_train_jobs_total{result=\"succeeded\"} 1"));
  EXPECT_THAT(metrics, HasSubstr("motion_model_info{model=\"classifier-balance\",version=\"2\"} 1"));
  EXPECT_THAT(metrics, ::testing::Not(HasSubstr("version=\"1\"")));
}

TEST_F(ServerTest, APublishTheGateRefusesIsStoredAsACandidateAndForceServesIt) {
  start();
  v1::TrainRequest r = tiny_train();
  r.set_publish(true);
  std::vector<v1::TrainEvent> events;
  ASSERT_TRUE(train(r, &events).ok());
  ASSERT_TRUE(events.back().has_finished());
  const v1::TrainFinished& refused = events.back().finished();
  EXPECT_TRUE(refused.published());
  EXPECT_EQ(refused.version(), 2);
  EXPECT_FALSE(refused.gate().passed());
  EXPECT_THAT(refused.gate().reason(), HasSubstr("no reference evaluation set"));
  EXPECT_TRUE(fs::exists(fs::path(model_dir()) / "2" / "model.ckpt"));
  v1::ModelInfo info = list().models(0);
  EXPECT_EQ(info.version(), 1);  // what is served by default did not change
  EXPECT_EQ(info.version_labels().at("candidate"), 2);
  EXPECT_THAT(info.unserved_versions(), ::testing::ElementsAre(2));
  EXPECT_EQ(classified_by(), 1);
  v1::ModelVersion candidate;
  candidate.set_label("candidate");
  EXPECT_EQ(classified_by(candidate), 2);  // asked for by name only
  // A restart does not serve it either.
  server_.reset();
  start();
  EXPECT_EQ(classified_by(), 1);

  // Trained on the reference corpus: refused, whatever the figures.
  write_reference(R"({"simulated": {"seed": 5, "participants": 1}, "tolerance": 1})");
  events.clear();
  ASSERT_TRUE(train(r, &events).ok());
  EXPECT_FALSE(events.back().finished().gate().passed());
  EXPECT_THAT(events.back().finished().gate().reason(), HasSubstr("trained on the reference corpus (seed 5)"));
  EXPECT_EQ(classified_by(), 1);

  // force serves it, and says so.
  r.set_force(true);
  events.clear();
  ASSERT_TRUE(train(r, &events).ok());
  const v1::TrainFinished& forced = events.back().finished();
  EXPECT_EQ(forced.version(), 4);
  EXPECT_TRUE(forced.gate().passed());
  EXPECT_TRUE(forced.gate().forced());
  EXPECT_THAT(forced.gate().reason(), HasSubstr("by force"));
  EXPECT_EQ(classified_by(), 4);
  info = list().models(0);
  EXPECT_THAT(info.unserved_versions(), ::testing::ElementsAre(2, 3));
}

TEST_F(ServerTest, CancelledTrainStopsQuicklyOneJobAtATimeAndTheModelIsUntouched) {
  ServerOptions o = options();
  o.service.max_in_flight = 2;
  start(o);
  v1::TrainRequest r = tiny_train(10000);
  r.set_publish(true);
  grpc::ClientContext ctx;
  deadline(ctx, kTrainDeadlineSeconds);
  auto reader = stub_->Train(&ctx, r);
  v1::TrainEvent e;
  ASSERT_TRUE(reader->Read(&e));  // the job is running
  EXPECT_TRUE(server_->service().training());
  expect_status(train(tiny_train()), grpc::StatusCode::RESOURCE_EXHAUSTED, "already running");
  // Skip ahead to training proper so the cancel lands inside run_classifier.
  while (!(e.has_progress() && e.progress().phase() == "train") && reader->Read(&e)) {
  }
  const auto t0 = std::chrono::steady_clock::now();
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  for (int i = 0; i < 40 && server_->service().training(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(server_->service().training());
  // The product promises 2 s (measured by hand, well under); the bound here is
  // loose so a loaded CI machine under ASan cannot make the test flaky, and
  // still far below the minutes the remaining epochs would take.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(model_versions(model_dir()), (std::vector<int64_t>{1}));
  EXPECT_EQ(list().models(0).version(), 1);
  EXPECT_THAT(server_->metrics().serialize(), HasSubstr("motion_train_jobs_total{result=\"cancelled\"} 1"));
}

// A generator through Train: a tiny run (2 participants, 1 copy: 15 critic steps an epoch).
v1::TrainRequest tiny_generator_train(uint32_t epochs = 1) {
  v1::TrainRequest r;
  r.set_target("generator");
  r.mutable_simulated()->set_seed(5);
  r.mutable_simulated()->set_participants(2);
  v1::GeneratorHyperparameters& g = *r.mutable_generator();
  g.set_epochs(epochs);
  g.set_batch_size(16);
  g.set_n_critic(2);
  g.set_augmentation_factor(1);
  g.set_held_out_participants(0);
  g.set_output("rigid-markers");
  g.set_model("generator-trained");
  return r;
}

// A generator job goes through the same gate as a classifier job: the token,
// then the one-job limit.
TEST_F(ServerTest, AGeneratorJobNeedsTheTokenAndIsRefusedWhileAnotherJobRuns) {
  ServerOptions o = options();
  o.service.auth_token = "s3cret";
  start(o);
  expect_status(train(tiny_generator_train()), grpc::StatusCode::UNAUTHENTICATED, "authorization");
  expect_status(train(tiny_generator_train(), nullptr, "wrong"), grpc::StatusCode::UNAUTHENTICATED,
                "invalid bearer token");
  grpc::ClientContext ctx;
  deadline(ctx, kTrainDeadlineSeconds);
  ctx.AddMetadata("authorization", "Bearer s3cret");
  auto reader = stub_->Train(&ctx, tiny_train(10000));
  v1::TrainEvent e;
  ASSERT_TRUE(reader->Read(&e));  // the classifier job is running
  expect_status(train(tiny_generator_train(), nullptr, "s3cret"), grpc::StatusCode::RESOURCE_EXHAUSTED,
                "already running");
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_FALSE(fs::exists(root_ / "models" / "generator-trained"));
}

TEST_F(ServerTest, TrainGeneratorPublishesAVersionThatGenerateServes) {
  start();
  v1::TrainRequest r = tiny_generator_train();
  r.set_publish(true);
  std::vector<v1::TrainEvent> events;
  const grpc::Status s = train(r, &events);
  ASSERT_TRUE(s.ok()) << s.error_message();
  bool started = false, epoch = false, checkpoint = false;
  for (const auto& e : events) {
    started = started || (e.has_started() && e.started().model_name() == "generator-trained");
    epoch = epoch ||
            (e.has_progress() && e.progress().phase() == "train" && e.progress().metrics().contains("wasserstein"));
    checkpoint = checkpoint || (e.has_checkpoint() && e.checkpoint().path().find(".training/") != std::string::npos);
  }
  EXPECT_TRUE(started && epoch && checkpoint);
  ASSERT_TRUE(events.back().has_finished());
  const v1::TrainFinished& f = events.back().finished();
  EXPECT_TRUE(f.published());
  EXPECT_EQ(f.version(), 1);
  EXPECT_TRUE(f.gate().passed());  // the first version of a new folder serves
  EXPECT_EQ(f.metrics().at("epochs_run"), 1);
  EXPECT_GT(f.metrics().at("critic_steps"), 0);
  const fs::path dir = root_ / "models" / "generator-trained";
  EXPECT_TRUE(fs::exists(dir / "1" / "model.ckpt"));
  EXPECT_TRUE(fs::exists(dir / "1" / "training.log"));
  EXPECT_FALSE(fs::exists(dir / ".training")) << "a published job leaves no checkpoint";
  v1::GenerateRequest g;
  (*g.mutable_labels())["weight"] = "heavy";
  (*g.mutable_labels())["balance"] = "balanced";
  g.set_model("generator-trained");
  g.set_count(1);
  v1::GenerateResponse response;
  const grpc::Status generated = generate(g, &response);
  ASSERT_TRUE(generated.ok()) << generated.error_message();
  EXPECT_EQ(response.model_name(), "generator-trained");
  EXPECT_EQ(response.model_version(), 1);
  EXPECT_EQ(response.sequences_size(), 1);

  // A second publish into the folder is a candidate: Generate keeps version 1.
  events.clear();
  ASSERT_TRUE(train(r, &events).ok());
  EXPECT_EQ(events.back().finished().version(), 2);
  EXPECT_FALSE(events.back().finished().gate().passed());
  ASSERT_TRUE(generate(g, &response).ok());
  EXPECT_EQ(response.model_version(), 1);
}

TEST_F(ServerTest, ACancelledGeneratorJobKeepsItsCheckpointAndAnotherJobResumesIt) {
  start();
  v1::TrainRequest r = tiny_generator_train(100000);
  r.set_publish(true);
  grpc::ClientContext ctx;
  deadline(ctx, kTrainDeadlineSeconds);
  auto reader = stub_->Train(&ctx, r);
  v1::TrainEvent e;
  std::string job, checkpoint;
  while (reader->Read(&e)) {
    if (e.has_started()) job = e.started().job_id();
    if (e.has_checkpoint()) {
      checkpoint = e.checkpoint().path();
      break;
    }
  }
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_FALSE(job.empty());
  EXPECT_EQ(checkpoint, "generator-trained/.training/" + job + ".ckpt");
  EXPECT_TRUE(fs::exists(root_ / "models" / checkpoint));
  EXPECT_FALSE(fs::exists(root_ / "models" / "generator-trained" / "1")) << "cancelled: nothing published";
  for (int i = 0; i < 100 && server_->service().training(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));

  v1::TrainRequest resumed = tiny_generator_train();
  resumed.mutable_generator()->set_resume_job(job);
  resumed.set_publish(true);
  std::vector<v1::TrainEvent> events;
  const grpc::Status s = train(resumed, &events);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(events.back().finished().version(), 1);
  const Checkpoint published = load_checkpoint((root_ / "models" / "generator-trained" / "1" / "model.ckpt").string());
  EXPECT_THAT(published.metadata.at("provenance.resumed_from"),
              HasSubstr(job + ".ckpt (weights, Adam states and draws)"));
}

TEST_F(ServerTest, SaturatedServerAnswersResourceExhausted) {
  ServerOptions o = options();
  o.service.max_in_flight = 1;
  start(o);
  grpc::ClientContext ctx;
  deadline(ctx, kTrainDeadlineSeconds);
  auto reader = stub_->Train(&ctx, tiny_train(10000));
  v1::TrainEvent e;
  ASSERT_TRUE(reader->Read(&e));
  // The running Train holds the one sync slot; Classify and Generate have their own queue.
  grpc::ClientContext list_ctx;
  deadline(list_ctx);
  v1::ListModelsResponse models;
  expect_status(stub_->ListModels(&list_ctx, {}, &models), grpc::StatusCode::RESOURCE_EXHAUSTED,
                "1 requests in flight (the limit)");
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  EXPECT_TRUE(classify(request).ok());
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  reader->Finish();
}

// ---------------------------------------------------------------- Versions

TEST_F(ServerTest, ClassifyAndGenerateAskForAVersionOrALabel) {
  publish_model_version(model_dir(), fitted_model(Task::kBalance, 9).to_checkpoint());
  std::ofstream(fs::path(model_dir()) / kVersionConfigFileName) << R"({"labels": {"stable": 1, "canary": 2}})";
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  start();
  const v1::ModelInfo info = list().models(0);
  EXPECT_EQ(info.policy(), "latest");
  EXPECT_FALSE(info.policy_from_file());
  EXPECT_EQ(info.version(), 1);  // stable
  EXPECT_THAT(info.serving_versions(), ::testing::ElementsAre(1, 2));
  EXPECT_EQ(info.version_labels().at("canary"), 2);
  EXPECT_EQ(classified_by(), 1);
  v1::ModelVersion v;
  v.set_label("canary");
  EXPECT_EQ(classified_by(v), 2);
  v.set_number(2);
  EXPECT_EQ(classified_by(v), 2);
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  request.mutable_version()->set_number(5);
  expect_status(classify(request), grpc::StatusCode::NOT_FOUND,
                "version 5 is not serving (serving versions 1, 2; labels canary=2, stable=1)");
  request.mutable_version()->set_label("nightly");
  expect_status(classify(request), grpc::StatusCode::NOT_FOUND, "label 'nightly' is not serving");
  request.mutable_version()->set_label("a b");
  expect_status(classify(request), grpc::StatusCode::INVALID_ARGUMENT, "version.label");
  request.mutable_version()->set_number(-1);
  expect_status(classify(request), grpc::StatusCode::INVALID_ARGUMENT, "version.number: must be >= 1");

  v1::GenerateRequest g;
  (*g.mutable_labels())["weight"] = "heavy";
  (*g.mutable_labels())["balance"] = "balanced";
  g.set_count(1);
  g.set_model("generator-cond");
  v1::GenerateResponse out;
  const grpc::Status generated = generate(g, &out);
  ASSERT_TRUE(generated.ok()) << generated.error_message();
  EXPECT_EQ(out.model_version(), 2);
  g.mutable_version()->set_number(1);  // latest serves 2 only
  expect_status(generate(g), grpc::StatusCode::NOT_FOUND,
                "model generator-cond: version 1 is not serving (serving versions 2; labels none)");
  std::ofstream(fs::path(generator_dir()) / kVersionConfigFileName) << R"({"labels": {"canary": 1}})";
  server_->reload();
  g.mutable_version()->set_label("canary");
  ASSERT_TRUE(generate(g, &out).ok());
  EXPECT_EQ(out.model_version(), 1);
  g.clear_version();
  ASSERT_TRUE(generate(g, &out).ok());
  EXPECT_EQ(out.model_version(), 2);  // no stable label: the newest

  const std::string metrics = server_->metrics().serialize();
  EXPECT_THAT(metrics, HasSubstr("motion_model_requests_total{model=\"classifier-balance\",version=\"1\"} 1"));
  EXPECT_THAT(metrics, HasSubstr("motion_model_requests_total{model=\"classifier-balance\",version=\"2\"} 2"));
  EXPECT_THAT(metrics, HasSubstr("motion_model_requests_total{model=\"generator-cond\",version=\"1\"} 1"));
  EXPECT_THAT(metrics, HasSubstr("motion_model_info{model=\"classifier-balance\",version=\"1\"} 1"));
  EXPECT_THAT(metrics, HasSubstr("motion_model_info{model=\"classifier-balance\",version=\"2\"} 1"));
}

TEST_F(ServerTest, StartUpServesThePreviousVersionWhenTheNewestIsBrokenAndCleansStaging) {
  fs::create_directories(fs::path(model_dir()) / "2");
  std::ofstream(fs::path(model_dir()) / "2" / "model.ckpt") << "MOTNCKPT but not really a checkpoint";
  const fs::path staging = fs::path(model_dir()) / (".staging-3-" + std::to_string(::getpid()));
  fs::create_directories(staging);
  start();
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(health(), grpc::health::v1::HealthCheckResponse::SERVING);
  const v1::ModelInfo info = list().models(0);
  EXPECT_EQ(info.state(), v1::MODEL_STATE_AVAILABLE);
  EXPECT_EQ(info.version(), 1);
  EXPECT_THAT(info.failed_versions().at(2), HasSubstr("version 2 failed to load"));
  EXPECT_EQ(classified_by(), 1);
  EXPECT_THAT(server_->metrics().serialize(),
              HasSubstr("motion_model_load_failed{model=\"classifier-balance\",version=\"2\"} 1"));
}

TEST_F(ServerTest, UpdateModelVersionsNeedsTheTokenAndARollbackSurvivesARestart) {
  publish_model_version(model_dir(), fitted_model(Task::kBalance, 9).to_checkpoint());
  ServerOptions o = options();
  o.service.auth_token = "s3cret";
  start(o);
  EXPECT_EQ(classified_by(), 2);
  v1::UpdateModelVersionsRequest rollback;
  rollback.set_model("classifier-balance");
  rollback.set_policy("specific:1");
  expect_status(update_versions(rollback), grpc::StatusCode::UNAUTHENTICATED, "authorization");
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("authorization", "Bearer s3cret");
    ctx.TryCancel();
    v1::UpdateModelVersionsResponse response;
    EXPECT_EQ(stub_->UpdateModelVersions(&ctx, rollback, &response).error_code(), grpc::StatusCode::CANCELLED);
  }
  v1::UpdateModelVersionsRequest bad = rollback;
  bad.set_policy("oldest");
  expect_status(update_versions(bad, nullptr, "s3cret"), grpc::StatusCode::INVALID_ARGUMENT, "unknown policy");
  bad = rollback;
  bad.set_model("classifier-colour");
  expect_status(update_versions(bad, nullptr, "s3cret"), grpc::StatusCode::NOT_FOUND, "no model folder");
  bad = rollback;
  (*bad.mutable_set_labels())["stable"] = 7;
  expect_status(update_versions(bad, nullptr, "s3cret"), grpc::StatusCode::INVALID_ARGUMENT,
                "version 7 is not on disk");
  EXPECT_EQ(classified_by(), 2);  // nothing applied by a refused change

  v1::UpdateModelVersionsResponse response;
  ASSERT_TRUE(update_versions(rollback, &response, "s3cret").ok());
  EXPECT_EQ(response.model().version(), 1);
  EXPECT_EQ(response.model().policy(), "specific:1");
  EXPECT_TRUE(response.model().policy_from_file());
  EXPECT_EQ(classified_by(), 1);
  server_.reset();  // a restart keeps the rollback
  start(o);
  EXPECT_EQ(classified_by(), 1);
  EXPECT_EQ(list().models(0).policy(), "specific:1");

  // A label moves the default; "default" returns to the server's policy.
  v1::UpdateModelVersionsRequest label;
  label.set_model("classifier-balance");
  label.set_policy("default");
  (*label.mutable_set_labels())["stable"] = 2;
  ASSERT_TRUE(update_versions(label, &response, "s3cret").ok());
  EXPECT_EQ(response.model().policy(), "latest");
  EXPECT_EQ(classified_by(), 2);
  (*label.mutable_set_labels())["stable"] = 0;  // removes it
  label.add_unserve(2);
  ASSERT_TRUE(update_versions(label, &response, "s3cret").ok());
  EXPECT_EQ(classified_by(), 1);
  EXPECT_TRUE(response.model().version_labels().empty());
}

// ---------------------------------------------------------------- Metrics

using testing_support::http_get;

// The value of the sample line that starts with `series` (name{labels}), or NaN.
double sample(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  }
  return NAN;
}

// ---------------------------------------------------------------- Request queue

v1::GenerateRequest heavy_balanced() {
  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavy";
  (*r.mutable_labels())["balance"] = "balanced";
  r.set_seed(3);
  r.set_count(1);
  return r;
}

// An asynchronous Generate (the client's callback API); wait() returns its status.
struct PendingGenerate {
  grpc::ClientContext ctx;
  v1::GenerateRequest request;
  v1::GenerateResponse response;
  std::promise<grpc::Status> promise;
  std::future<grpc::Status> done = promise.get_future();
  PendingGenerate(v1::MotionService::Stub& stub, v1::GenerateRequest r) : request(std::move(r)) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    stub.async()->Generate(&ctx, &request, &response, [this](grpc::Status s) { promise.set_value(std::move(s)); });
  }
  grpc::Status wait() { return done.get(); }
};

TEST_F(ServerTest, QueuedGenerateAndClassifyAreRefusedWhenTheQueueIsFull) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  ServerOptions o = options();
  o.service.max_in_flight = 1;  // one request may wait
  o.service.request_workers = 1;
  start(o);
  ASSERT_NE(server_->service().request_queue(), nullptr);
  QueueBlocker blocker(*server_->service().request_queue());
  PendingGenerate waiting(*stub_, heavy_balanced());
  while (server_->service().request_queue()->waiting() < 1) std::this_thread::yield();
  expect_status(generate(heavy_balanced()), grpc::StatusCode::RESOURCE_EXHAUSTED,
                "1 requests waiting (the limit, --max-in-flight)");
  v1::ClassifyRequest classify_request;
  *classify_request.add_sequences() = carry_sequence();
  expect_status(classify(classify_request), grpc::StatusCode::RESOURCE_EXHAUSTED, "requests waiting");
  // Health and ListModels do not wait behind the engine.
  EXPECT_EQ(health(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_GE(list().models_size(), 1);
  // The waiting call is in flight from its arrival.
  EXPECT_EQ(sample(server_->metrics().serialize(), "motion_requests_in_flight"), 1);
  blocker.release();
  const grpc::Status s = waiting.wait();
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(waiting.response.sequences_size(), 1);
  while (sample(server_->metrics().serialize(), "motion_requests_in_flight") != 0) std::this_thread::yield();
  EXPECT_THAT(server_->metrics().serialize(),
              HasSubstr("grpc_server_handled_total{grpc_code=\"ResourceExhausted\",grpc_method=\"Generate\""));
}

TEST_F(ServerTest, GenerateCancelledOrPastItsDeadlineWhileQueuedIsNotRun) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  ServerOptions o = options();
  o.service.request_workers = 1;
  start(o);
  QueueBlocker blocker(*server_->service().request_queue());
  auto cancelled = std::make_unique<PendingGenerate>(*stub_, heavy_balanced());
  while (server_->service().request_queue()->waiting() < 1) std::this_thread::yield();
  cancelled->ctx.TryCancel();
  EXPECT_EQ(cancelled->wait().error_code(), grpc::StatusCode::CANCELLED);
  // A deadline that passes while the call waits.
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(200));
  v1::GenerateRequest request = heavy_balanced();
  v1::GenerateResponse response;
  std::promise<grpc::Status> late;
  stub_->async()->Generate(&ctx, &request, &response, [&late](grpc::Status s) { late.set_value(std::move(s)); });
  // The server's deadline is its own: when the call arrived plus the timeout
  // left, so it can pass after the client's. Once the call waits in the queue
  // (beside the cancelled one), the server's deadline is at most 200 ms away;
  // the blocker is released only after that.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (server_->service().request_queue()->waiting() < 2 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::yield();
  }
  const auto queued = std::chrono::system_clock::now();
  EXPECT_EQ(late.get_future().get().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  std::this_thread::sleep_until(queued + std::chrono::milliseconds(210));
  blocker.release();
  // The server answered both without generating: no motion counted, and the queue is empty again.
  while (server_->service().request_queue()->waiting() > 0) std::this_thread::yield();
  EXPECT_TRUE(generate(heavy_balanced()).ok());
  const std::string metrics = server_->metrics().serialize();
  EXPECT_EQ(sample(metrics, "motion_generated_sequences_total"), 1);
  EXPECT_THAT(metrics, HasSubstr("grpc_server_handled_total{grpc_code=\"Canceled\",grpc_method=\"Generate\""));
  EXPECT_THAT(metrics, HasSubstr("grpc_server_handled_total{grpc_code=\"DeadlineExceeded\",grpc_method=\"Generate\""));
}

TEST_F(ServerTest, InlineRequestsRunWithoutTheQueue) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  ServerOptions o = options();
  o.service.inline_requests = true;
  start(o);
  EXPECT_EQ(server_->service().request_queue(), nullptr);
  v1::GenerateResponse a, b;
  ASSERT_TRUE(generate(heavy_balanced(), &a).ok());
  ASSERT_TRUE(generate(heavy_balanced(), &b).ok());
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  v1::ClassifyRequest classify_request;
  *classify_request.add_sequences() = carry_sequence();
  EXPECT_TRUE(classify(classify_request).ok());
}

TEST_F(ServerTest, MaxConnectionAgeSendsClientsAwayToReconnect) {
  ServerOptions o = options();
  o.listen = "127.0.0.1:0";
  o.max_connection_age_ms = 300;
  start(o);
  const auto tcp =
      grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials());
  const auto stub = v1::MotionService::NewStub(tcp);
  auto call = [&stub] {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ListModelsResponse r;
    return stub->ListModels(&ctx, {}, &r);
  };
  ASSERT_TRUE(call().ok());
  EXPECT_EQ(tcp->GetState(false), GRPC_CHANNEL_READY);
  // After the age (+-10 % jitter) the server sends GOAWAY and the connection
  // goes; without the option it would stay READY (the client's idle timeout is 30 min).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (tcp->GetState(false) == GRPC_CHANNEL_READY && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(tcp->GetState(false), GRPC_CHANNEL_READY);
  // The next call connects again by itself.
  EXPECT_TRUE(call().ok());
}

TEST_F(ServerTest, ASecondServerCannotListenOnAPortInUse) {
  ServerOptions o = options();
  o.listen = "127.0.0.1:0";
  start(o);
  ServerOptions same = options();
  same.listen = "127.0.0.1:" + std::to_string(server_->port());
  MotionServer second(same);
  try {
    second.start();
    FAIL() << "a second server started on port " << server_->port();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot listen on '" + same.listen + "'"));
  }
  const auto tcp = grpc::CreateChannel(same.listen, grpc::InsecureChannelCredentials());
  grpc::ClientContext ctx;
  deadline(ctx);
  v1::ListModelsResponse r;
  EXPECT_TRUE(v1::MotionService::NewStub(tcp)->ListModels(&ctx, {}, &r).ok());
}

TEST_F(ServerTest, MetricsAreScrapedOverHttp) {
  ServerOptions o = options();
  o.listen = "127.0.0.1:0";
  o.metrics_listen = "127.0.0.1:0";
  start(o);
  ASSERT_GT(server_->port(), 0);
  ASSERT_GT(server_->metrics_port(), 0);
  // A real loopback client this time.
  auto stub = v1::MotionService::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
  v1::ClassifyRequest request;
  *request.add_sequences() = carry_sequence();
  *request.add_sequences() = carry_sequence();
  for (int i = 0; i < 3; ++i) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ClassifyResponse response;
    ASSERT_TRUE(stub->Classify(&ctx, request, &response).ok());
  }
  {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ClassifyResponse response;
    EXPECT_EQ(stub->Classify(&ctx, v1::ClassifyRequest{}, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  const std::string reply = http_get(server_->metrics_port(), "/metrics");
  ASSERT_THAT(reply, HasSubstr("200 OK"));
  const std::string body = reply.substr(reply.find("\r\n\r\n") + 4);
  const std::string labels = "grpc_method=\"Classify\",grpc_service=\"motion.v1.MotionService\",grpc_type=\"unary\"";
  EXPECT_EQ(sample(body, "grpc_server_started_total{" + labels + "}"), 4);
  EXPECT_EQ(sample(body, "grpc_server_handled_total{grpc_code=\"OK\"," + labels + "}"), 3);
  EXPECT_EQ(sample(body, "grpc_server_handled_total{grpc_code=\"InvalidArgument\"," + labels + "}"), 1);
  EXPECT_EQ(sample(body, "grpc_server_handling_seconds_count{" + labels + "}"), 4);
  EXPECT_EQ(sample(body, "motion_classified_sequences_total"), 6);
  EXPECT_EQ(sample(body, "motion_generated_sequences_total"), 0);
  EXPECT_EQ(sample(body, "motion_requests_in_flight"), 0);
  EXPECT_EQ(sample(body, "motion_train_progress_ratio"), 0);
  EXPECT_EQ(sample(body, "motion_model_info{model=\"classifier-balance\",version=\"1\"}"), 1);
  EXPECT_EQ(sample(body, "motion_train_jobs_total{result=\"failed\"}"), 0);
}

// Every serving version is listed with what a request to it may ask: a candidate reached by its label
// too, with its scene inputs' trained ranges, before it is the default version.
TEST_F(ServerTest, ListModelsDescribesEveryServingGeneratorVersionWithItsSceneRanges) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  publish_model_version(generator_dir(), testing_support::untrained_scene_generator_model().to_checkpoint());
  std::ofstream(fs::path(generator_dir()) / "versions.json") << R"({"labels": {"candidate": 2}, "unserved": [2]})";
  start();
  const v1::ListModelsResponse models = list();
  const v1::ModelInfo* info = listed(models, "generator-cond");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->version(), 1);
  EXPECT_EQ(info->labels_size(), 2);
  EXPECT_EQ(info->scene_inputs_size(), 0);  // the default version knows no scene
  ASSERT_EQ(info->version_schemas_size(), 2);
  const v1::GeneratorVersionSchema& study = info->version_schemas(0);
  EXPECT_EQ(study.version(), 1);
  EXPECT_EQ(study.labels_size(), 2);
  EXPECT_EQ(study.scene_inputs_size(), 0);
  const v1::GeneratorVersionSchema& candidate = info->version_schemas(1);
  EXPECT_EQ(candidate.version(), 2);
  const std::vector<SceneInput> trained = testing_support::untrained_scene_generator_model().schema().scene_inputs();
  ASSERT_EQ(candidate.scene_inputs_size(), static_cast<int>(trained.size()));
  for (std::size_t i = 0; i < trained.size(); ++i) {
    const v1::SceneInputRange& r = candidate.scene_inputs(static_cast<int>(i));
    EXPECT_EQ(r.name(), trained[i].name);
    EXPECT_EQ(r.min(), trained[i].lo);
    EXPECT_EQ(r.max(), trained[i].hi);
    EXPECT_EQ(r.default_value(), trained[i].default_value);
  }
  EXPECT_EQ(candidate.scene_inputs(0).name(), "bowl_end_x_m");
}

TEST_F(ServerTest, ListModelsMarksTheGeneratorARequestWithoutAModelNameReaches) {
  publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  publish_model_version((root_ / "models" / "generator-plain").string(), test_generator_model().to_checkpoint());
  start();
  const auto marked = [this] {
    const v1::ListModelsResponse models = list();
    std::vector<std::string> names;
    for (const v1::ModelInfo& m : models.models())
      if (m.default_generator()) names.push_back(m.name());
    return names;
  };
  const auto unnamed_reaches = [this] {
    v1::GenerateRequest r;
    (*r.mutable_labels())["weight"] = "heavy";
    (*r.mutable_labels())["balance"] = "balanced";
    r.set_count(1);
    v1::GenerateResponse out;
    const grpc::Status status = generate(r, &out);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return out.model_name();
  };
  // Without a folder named "generator", the first serving one by name.
  EXPECT_EQ(marked(), std::vector<std::string>{"generator-cond"});
  EXPECT_EQ(unnamed_reaches(), "generator-cond");
  publish_model_version((root_ / "models" / "generator").string(), test_generator_model().to_checkpoint());
  server_->reload();
  EXPECT_EQ(marked(), std::vector<std::string>{"generator"});
  EXPECT_EQ(unnamed_reaches(), "generator");
}

TEST_F(ServerTest, GenerateTakesTheSceneWithinTheGeneratorsTrainedRange) {
  publish_model_version(generator_dir(), testing_support::untrained_scene_generator_model().to_checkpoint());
  publish_model_version((root_ / "models" / "generator-plain").string(), test_generator_model().to_checkpoint());
  start();
  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavy";
  (*r.mutable_labels())["balance"] = "balanced";
  r.set_model("generator-cond");
  r.set_count(1);
  v1::Placement& p = *r.mutable_placement();
  p.set_bowl_start_x_m(0.5);
  p.set_facing_rad(1.0);
  p.set_bowl_end_x_m(0.5 + 2 * std::cos(1.0));  // 2 m straight ahead of the person
  p.set_bowl_end_y_m(2 * std::sin(1.0));
  p.set_end_table_height_m(0.9);
  v1::GenerateResponse ok;
  const grpc::Status status = generate(r, &ok);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const Trial t = to_trial(ok.sequences(0), "sequences[0]", Limits{});
  EXPECT_NEAR(pelvis_heading(t, 0), 1.0, 1e-4);
  EXPECT_NEAR(t.at(0, t.marker_index("BOWL"), 0), 0.5, 1e-5);
  v1::GenerateRequest far = r;
  far.mutable_placement()->set_bowl_end_x_m(0.5 + 4 * std::cos(1.0));
  far.mutable_placement()->set_bowl_end_y_m(4 * std::sin(1.0));
  expect_status(generate(far), grpc::StatusCode::INVALID_ARGUMENT,
                "placement.bowl_end_x_m: the end's distance ahead of the start 4 m is outside generator "
                "generator-cond's trained range [-3, 3] m");
  v1::GenerateRequest low = r;
  low.mutable_placement()->set_end_table_height_m(0.3);
  expect_status(generate(low), grpc::StatusCode::INVALID_ARGUMENT, "placement.end_table_height_m");
  v1::GenerateRequest plain = r;
  plain.set_model("generator-plain");
  expect_status(generate(plain), grpc::StatusCode::FAILED_PRECONDITION,
                "generator generator-plain has no scene inputs");
}

}  // namespace
}  // namespace motion::server
