// An attacker's requests against an in-process motiond: the cost of a request
// is known before the work and the logged status is the client's; bounds on
// rates and coordinates; client strings bounded in statuses and logs; engine
// faults answered INTERNAL with a request id; admin calls closed without a
// token; manifest entries confined under the data root; the metrics port
// answering every method and path; tasks bounded; version changes that
// cannot serve refused; integer fields checked at their type's limits.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <sstream>
#include <thread>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "server/convert.h"
#include "server/request_error.h"
#include "server/server.h"
#include "server/text_log_format.h"
#include "server/train_job.h"
#include "tests/support/generator_fixtures.h"
#include "tests/support/loopback_http.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// A generator whose engine misbehaves in a chosen way.
class FaultyGenerator : public GeneratorBackend {
 public:
  enum class Fault { kUnderstatesItsFrames, kShapeCheck, kNonFinite };
  explicit FaultyGenerator(Fault fault) : fault_(fault) {}
  std::string name() const override { return "generator"; }
  int64_t version() const override { return 3; }
  std::vector<LabelSchemaEntry> label_schema() const override { return {{"weight", {"heavy", "heaviest"}, ""}}; }
  int64_t max_frames(double) const override { return 1; }
  std::vector<GeneratedSequence> generate(const GenerationRequest& r) const override {
    if (fault_ == Fault::kShapeCheck) throw std::invalid_argument("conv1d: input (8, 47) does not match weight (48)");
    std::vector<GeneratedSequence> out;
    for (uint32_t i = 0; i < r.count; ++i) {
      SyntheticCarryOptions o;
      o.seed = r.seed + i;
      o.duration_s = 4;
      out.push_back({make_synthetic_carry(o), 4.0});
      if (fault_ == Fault::kNonFinite) out.back().trial.positions[7] = INFINITY;
    }
    return out;
  }

 private:
  Fault fault_;
};

class HardeningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("motion_hardening_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "data");
    ClassifierModel model(Task::kBalance, ClassifierArchitecture::kHierarchical, 3);
    const PreparedSequence p = prepare_for_classification(make_synthetic_carry(), model.preprocessing);
    model.normalization = FeatureNormalization::fit({p.features, p.features * 1.01f});
    publish_model_version((root_ / "models" / "classifier-balance").string(), model.to_checkpoint());
    // The server's log as text lines, as motiond writes them.
    previous_logger_ = spdlog::default_logger();
    auto logger = std::make_shared<spdlog::logger>("motiond", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_));
    logger->set_formatter(make_text_log_formatter());
    logger->set_level(spdlog::level::info);
    spdlog::set_default_logger(logger);
  }
  void TearDown() override {
    server_.reset();
    spdlog::set_default_logger(previous_logger_);
    fs::remove_all(root_);
  }

  ServerOptions options() const {
    ServerOptions o;
    o.listen = "";
    o.service.model_root = (root_ / "models").string();
    o.service.data_root = (root_ / "data").string();
    o.service.limits.max_count = 8;
    o.service.insecure_admin = true;
    return o;
  }
  void start(ServerOptions o) {
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  static void deadline(grpc::ClientContext& ctx) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  }
  grpc::Status generate(const v1::GenerateRequest& r) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::GenerateResponse response;
    return stub_->Generate(&ctx, r, &response);
  }
  grpc::Status classify(const v1::ClassifyRequest& r) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ClassifyResponse response;
    return stub_->Classify(&ctx, r, &response);
  }
  grpc::Status reload() {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ReloadModelsResponse response;
    return stub_->ReloadModels(&ctx, {}, &response);
  }
  grpc::Status train(const v1::TrainRequest& request) {
    grpc::ClientContext ctx;
    deadline(ctx);
    auto reader = stub_->Train(&ctx, request);
    v1::TrainEvent e;
    while (reader->Read(&e)) {
    }
    return reader->Finish();
  }
  // The log lines of calls to `method`.
  std::vector<std::string> rpc_lines(const std::string& method) const {
    std::vector<std::string> lines;
    std::istringstream in(log_.str());
    for (std::string line; std::getline(in, line);)
      if (line.find(" method=" + method + " ") != std::string::npos) lines.push_back(line);
    return lines;
  }
  std::string metrics() const { return server_->metrics().serialize(); }

  static v1::GenerateRequest heavy(uint32_t count, double rate_hz) {
    v1::GenerateRequest r;
    (*r.mutable_labels())["weight"] = "heavy";
    (*r.mutable_labels())["balance"] = "balanced";
    r.set_count(count);
    r.set_output_frame_rate_hz(rate_hz);
    return r;
  }
  static v1::ClassifyRequest carry() {
    v1::ClassifyRequest r;
    *r.add_sequences() = to_sequence(make_synthetic_carry());
    return r;
  }

  fs::path root_;
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_logger_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

// ---------------------------------------------------------------- 1. cost known before work

TEST_F(HardeningTest, GenerateTooLargeForTheMessageLimitIsRefusedBeforeAnyWork) {
  publish_model_version((root_ / "models" / "generator").string(),
                        testing_support::untrained_generator_model().to_checkpoint());
  ServerOptions o = options();
  o.max_message_bytes = 64 << 10;
  start(o);
  const grpc::Status s = generate(heavy(8, 1000));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("count x output_frame_rate_hz: the response would be up to"));
  EXPECT_THAT(s.error_message(), HasSubstr("message limit of 65536 bytes (--max-message-bytes)"));
  EXPECT_THAT(metrics(), HasSubstr("motion_generated_sequences_total 0"));  // nothing was generated
  EXPECT_TRUE(generate(heavy(8, 0)).ok());                                  // the native 32 frames fit

  o = options();
  o.service.limits.max_request_memory_bytes = 4 << 20;
  server_.reset();
  start(o);
  EXPECT_THAT(generate(heavy(8, 1000)).error_message(), HasSubstr("per-request memory budget of 4 MiB"));
}

TEST_F(HardeningTest, TheLoggedAndCountedStatusIsTheOneTheClientReceived) {
  ServerOptions o = options();
  o.max_message_bytes = 64 << 10;
  start(o);
  // A backend that understates its output: caught after the work, before gRPC refuses to send it.
  server_->models().set_generator(std::make_shared<FaultyGenerator>(FaultyGenerator::Fault::kUnderstatesItsFrames));
  v1::GenerateRequest r = heavy(8, 0);
  r.mutable_labels()->erase("balance");
  const grpc::Status s = generate(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("exceeds the message limit of 65536 bytes"));
  const std::vector<std::string> lines = rpc_lines("Generate");
  ASSERT_EQ(lines.size(), 1u) << log_.str();
  EXPECT_THAT(lines[0], HasSubstr("status=ResourceExhausted"));
  EXPECT_THAT(metrics(),
              HasSubstr("grpc_server_handled_total{grpc_code=\"ResourceExhausted\",grpc_method=\"Generate\""));
  EXPECT_THAT(metrics(), Not(HasSubstr("grpc_server_handled_total{grpc_code=\"OK\",grpc_method=\"Generate\"")));
}

// ---------------------------------------------------------------- 3. numbers

TEST_F(HardeningTest, RatesAndCoordinatesAreBoundedAndNonFiniteOutputIsNoLabel) {
  start(options());
  v1::ClassifyRequest r = carry();
  r.mutable_sequences(0)->set_positions(5, 3e38f);
  grpc::Status s = classify(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("sequences[0].positions[5]"));
  EXPECT_THAT(s.error_message(), HasSubstr("beyond the limit of +-1000"));
  r = carry();
  r.mutable_sequences(0)->set_frame_rate_hz(1.8e20);
  s = classify(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("sequences[0].frame_rate_hz: must be in (0, 10000"));
  v1::GenerateRequest g = heavy(1, 0);
  g.mutable_placement()->set_bowl_start_x_m(1e30);
  EXPECT_THAT(generate(g).error_message(), HasSubstr("placement: bowl_start_x_m and bowl_start_y_m must be within"));

  // A generator whose output is not finite: an error, never a motion.
  server_->models().set_generator(std::make_shared<FaultyGenerator>(FaultyGenerator::Fault::kNonFinite));
  g = heavy(1, 0);
  g.mutable_labels()->erase("balance");
  s = generate(g);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INTERNAL) << s.error_message();
  EXPECT_THAT(log_.str(), HasSubstr("has a non-finite position"));
}

// ---------------------------------------------------------------- 4. client strings

TEST_F(HardeningTest, ClientStringsAreCutInStatusesAndLogsAndCannotForgeLogLines) {
  start(options());
  v1::GenerateRequest r = heavy(1, 0);
  (*r.mutable_labels())[std::string(1'000'000, 'k')] = "v";
  grpc::Status s = generate(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("(1000000 bytes)"));
  EXPECT_LT(s.error_message().size(), 300u);
  r = heavy(1, 0);
  (*r.mutable_labels())["weight"] = "x\n2026-12-18T00:00:00.000 info rpc id=99 method=Generate status=OK";
  s = generate(r);
  EXPECT_THAT(s.error_message(), HasSubstr("unknown value 'x\\n2026"));
  v1::ClassifyRequest c = carry();
  c.add_tasks(std::string(100'000, 't'));
  EXPECT_LT(classify(c).error_message().size(), 300u);
  const std::vector<std::string> lines = rpc_lines("Generate");
  ASSERT_EQ(lines.size(), 2u) << log_.str();  // one line per call: the forged one is inside the second
  EXPECT_LT(lines[0].size(), 600u);
  EXPECT_THAT(lines[1], HasSubstr("status=InvalidArgument"));
  EXPECT_LT(log_.str().size(), 4000u);
}

// ---------------------------------------------------------------- 8. error taxonomy

TEST_F(HardeningTest, EngineFaultsAreInternalWithARequestIdLoggedInFull) {
  start(options());
  server_->models().set_generator(std::make_shared<FaultyGenerator>(FaultyGenerator::Fault::kShapeCheck));
  v1::GenerateRequest r = heavy(1, 0);
  r.mutable_labels()->erase("balance");
  const grpc::Status s = generate(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_THAT(s.error_message(), HasSubstr("internal error (request id "));
  EXPECT_THAT(s.error_message(), Not(HasSubstr("conv1d")));  // the details stay in the log
  EXPECT_THAT(s.error_message(), Not(HasSubstr("labels")));  // no client field is blamed
  const std::string id = s.error_message().substr(s.error_message().find("request id ") + 11);
  EXPECT_THAT(log_.str(), HasSubstr("rpc id=" + id.substr(0, id.find(')')) +
                                    " method=Generate internal error: conv1d: input (8, 47) does not match"));
  // A client's mistake in the same call path stays INVALID_ARGUMENT naming the field.
  r = heavy(1, 0);
  r.set_count(0);
  EXPECT_EQ(generate(r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // And in Classify: a trial the engine rejects for its content is the client's (InvalidTrial).
  v1::ClassifyRequest one_frame;
  v1::Sequence* seq = one_frame.add_sequences();
  seq->set_frame_rate_hz(100);
  seq->set_frames(1);
  seq->mutable_positions()->Resize(48, 0.5f);
  const grpc::Status c = classify(one_frame);
  EXPECT_EQ(c.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(c.error_message(), HasSubstr("sequences[0]: trial 'sequences[0]': needs at least 2 frames"));
}

// ---------------------------------------------------------------- 7. admin calls

TEST_F(HardeningTest, AdminCallsAreRefusedWithoutATokenUnlessInsecureAdmin) {
  ServerOptions o = options();
  o.service.insecure_admin = false;
  start(o);
  grpc::Status s = reload();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(s.error_message(), HasSubstr("--auth-token-file"));
  EXPECT_THAT(s.error_message(), HasSubstr("--insecure-admin"));
  v1::TrainRequest t;
  t.set_target("balance");
  t.mutable_simulated()->set_participants(2);
  EXPECT_EQ(train(t).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(classify(carry()).ok());  // the other methods stay open
  server_.reset();
  start(options());  // --insecure-admin
  EXPECT_TRUE(reload().ok());
}

// ---------------------------------------------------------------- 5. paths

TEST_F(HardeningTest, TrainRefusesManifestEntriesOutsideTheDataRoot) {
  start(options());
  const fs::path ds = root_ / "data" / "escape";
  fs::create_directories(ds);
  std::ofstream(root_ / "secret.csv") << "Trajectories\n";
  fs::create_symlink(root_ / "secret.csv", ds / "link.csv");
  for (const std::string file : {"../../secret.csv", "link.csv"}) {
    std::ofstream(ds / "manifest.csv") << "trial_id,participant,size,weight,balance,orientation,strategy,file\n"
                                       << "t1,P01,S,heavy,balanced,facing,B," << file << "\n";
    v1::TrainRequest t;
    t.set_target("balance");
    t.set_dataset("escape");
    const grpc::Status s = train(t);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << file << ": " << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr("resolves outside the data root")) << file;
  }
}

// ---------------------------------------------------------------- 2. memory across requests, connections

// Holds the server's one request worker until release().
class WorkerHold {
 public:
  explicit WorkerHold(RequestQueue& queue) {
    std::promise<void> started;
    // The work keeps its own copy of the future: the hold may be destroyed while the worker still waits on it.
    EXPECT_TRUE(queue.submit([released = released_, &started] {
      started.set_value();
      released.wait();
    }));
    started.get_future().wait();
  }
  ~WorkerHold() { release_.set_value(); }

 private:
  std::promise<void> release_;
  std::shared_future<void> released_ = release_.get_future().share();
};

TEST_F(HardeningTest, RequestsInFlightAreBoundedInBytes) {
  ServerOptions o = options();
  o.service.request_workers = 1;
  o.service.max_in_flight_bytes = 1 << 20;
  start(o);
  SyntheticCarryOptions long_carry;
  long_carry.duration_s = 40;  // 4001 frames x 48 floats: about 770 KB on the wire
  v1::ClassifyRequest big;
  *big.add_sequences() = to_sequence(make_synthetic_carry(long_carry));
  ASSERT_GT(big.ByteSizeLong(), 600'000u);
  grpc::Status first_status;
  std::promise<void> first_done;
  grpc::ClientContext first_ctx;
  deadline(first_ctx);
  v1::ClassifyResponse first_response;
  {
    WorkerHold hold(*server_->service().request_queue());
    stub_->async()->Classify(&first_ctx, &big, &first_response, [&](grpc::Status s) {
      first_status = std::move(s);
      first_done.set_value();
    });
    while (server_->service().request_queue()->waiting() < 1) std::this_thread::yield();
    const grpc::Status second = classify(big);  // 64 such calls were 1 GiB before the budget
    EXPECT_EQ(second.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << second.error_message();
    EXPECT_THAT(second.error_message(), HasSubstr("over the budget of 1048576 bytes (--max-in-flight-mib)"));
  }
  first_done.get_future().wait();
  EXPECT_NE(first_status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << first_status.error_message();
  // The worker gives the bytes back once the work has returned (just after the answer).
  for (int i = 0; i < 500 && server_->service().request_queue()->bytes_in_flight() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(server_->service().request_queue()->bytes_in_flight(), 0u);
}

using testing_support::connect_loopback;
using testing_support::http_get;

TEST_F(HardeningTest, IdleConnectionsCannotStallTheMetricsEndpoint) {
  ServerOptions o = options();
  o.metrics_listen = "127.0.0.1:0";
  start(o);
  // With prometheus-cpp's default of 2 threads, 2 connections that send nothing held both
  // until civetweb's 30 s request timeout and every scrape waited behind them.
  std::vector<int> idle;
  for (int i = 0; i < 6; ++i) idle.push_back(connect_loopback(server_->metrics_port()));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the server accept them
  EXPECT_THAT(http_get(server_->metrics_port(), "/metrics"), HasSubstr("200 OK"));
  for (const int fd : idle) ::close(fd);
}

TEST_F(HardeningTest, IdleClientConnectionsAreClosedAndStreamsPerConnectionCapped) {
  ServerOptions o = options();
  o.listen = "127.0.0.1:0";
  o.max_connection_idle_ms = 300;
  o.max_concurrent_streams = 1;
  start(o);
  const std::string target = "127.0.0.1:" + std::to_string(server_->port());
  const auto channel = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
  const auto stub = v1::MotionService::NewStub(channel);
  const auto list = [](v1::MotionService::Stub& s, int seconds) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
    v1::ListModelsResponse r;
    return s.ListModels(&ctx, {}, &r);
  };
  ASSERT_TRUE(list(*stub, 20).ok());
  // No calls for the idle time: the server sends GOAWAY and the connection goes.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (channel->GetState(false) == GRPC_CHANNEL_READY && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(channel->GetState(false), GRPC_CHANNEL_READY);

  // One stream per connection: a running Train holds it, a second call on the
  // connection waits; another connection is served.
  grpc::ClientContext train_ctx;
  deadline(train_ctx);
  v1::TrainRequest t;
  t.set_target("balance");
  t.mutable_simulated()->set_participants(2);
  t.mutable_classifier()->set_epochs(10000);
  auto reader = stub->Train(&train_ctx, t);
  v1::TrainEvent e;
  ASSERT_TRUE(reader->Read(&e));
  EXPECT_EQ(list(*stub, 1).error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  grpc::ChannelArguments separate;
  separate.SetInt("motion.test.connection", 2);  // its own connection, not the shared subchannel
  const auto other =
      v1::MotionService::NewStub(grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), separate));
  EXPECT_TRUE(list(*other, 20).ok());
  train_ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  reader->Finish();
}

// ---------------------------------------------------------------- metrics port, tasks, versions, integers

TEST_F(HardeningTest, TheMetricsPortAnswersEveryMethodAndPath) {
  ServerOptions o = options();
  o.metrics_listen = "127.0.0.1:0";
  start(o);
  const int port = server_->metrics_port();
  using testing_support::http_exchange;
  const auto ask = [&](const std::string& method, const std::string& path) {
    return http_exchange(port, method + " " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  };
  EXPECT_THAT(ask("GET", "/"), HasSubstr("HTTP/1.1 404"));
  EXPECT_THAT(ask("GET", "/favicon.ico"), HasSubstr("HTTP/1.1 404"));
  EXPECT_THAT(ask("HEAD", "/metrics"), HasSubstr("HTTP/1.1 200"));
  EXPECT_THAT(ask("POST", "/metrics"), HasSubstr("HTTP/1.1 405"));
  EXPECT_THAT(ask("OPTIONS", "/metrics"), HasSubstr("HTTP/1.1 405"));
  EXPECT_THAT(ask("BREW", "/metrics"), HasSubstr("HTTP/1.1 400"));
  EXPECT_THAT(http_get(port, "/metrics"), AllOf(HasSubstr("200 OK"), HasSubstr("motion_classify_streams_open 0")));
  EXPECT_TRUE(classify(carry()).ok());  // the server is alive
}

TEST_F(HardeningTest, TasksAreBoundedAndEachNamedOnce) {
  start(options());
  v1::ClassifyRequest r = carry();
  for (int i = 0; i < 70000; ++i) r.add_tasks("balance");
  grpc::Status s = classify(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("tasks: 70000 entries, more than the 3 tasks that exist"));
  r = carry();
  r.add_tasks("balance");
  r.add_tasks("balance");
  s = classify(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("tasks[1]: task 'balance' is listed twice"));
  // The stream's first chunk is checked the same way.
  grpc::ClientContext ctx;
  deadline(ctx);
  auto stream = stub_->ClassifyStream(&ctx);
  v1::ClassifyStreamRequest first;
  *first.mutable_sequence() = to_sequence(make_synthetic_carry());
  for (int i = 0; i < 20000; ++i) first.add_tasks("balance");
  stream->Write(first);
  stream->WritesDone();
  v1::ClassifyStreamEvent e;
  int events = 0;
  while (stream->Read(&e)) ++events;
  s = stream->Finish();
  EXPECT_EQ(events, 0);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("chunk[0].tasks: 20000 entries"));
}

TEST_F(HardeningTest, VersionChangesThatCannotServeAreRefused) {
  const std::string dir = (root_ / "models" / "classifier-balance").string();
  ClassifierModel model(Task::kBalance, ClassifierArchitecture::kHierarchical, 4);
  const PreparedSequence p = prepare_for_classification(make_synthetic_carry(), model.preprocessing);
  model.normalization = FeatureNormalization::fit({p.features, p.features * 1.01f});
  publish_model_version(dir, model.to_checkpoint());  // version 2
  start(options());
  const auto update = [&](const v1::UpdateModelVersionsRequest& r) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::UpdateModelVersionsResponse response;
    return stub_->UpdateModelVersions(&ctx, r, &response);
  };
  v1::UpdateModelVersionsRequest r;
  r.set_model("classifier-balance");
  r.add_unserve(1);
  r.add_unserve(2);
  grpc::Status s = update(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(s.error_message(), HasSubstr("model classifier-balance: the change is refused"));
  EXPECT_THAT(s.error_message(), HasSubstr("serves none of the versions on disk (1, 2; unserved: 1, 2)"));
  r.clear_unserve();
  r.add_unserve(999);
  s = update(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("unserve[0]: version 999 is not on disk (versions 1, 2)"));
  r.clear_unserve();
  r.add_serve(-5);
  r.add_serve(999);
  s = update(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("serve[0]: -5 is not a version number"));
  r.clear_serve();
  r.set_model(std::string(150, 'm') + "\n" + std::string(1, '\0') + std::string(150, 'n'));
  s = update(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(s.error_message(), Not(HasSubstr("\n")));
  EXPECT_THAT(s.error_message(), HasSubstr("... (302 bytes)"));
  EXPECT_LT(s.error_message().size(), 200u);
  r.set_model("classifier-balance");
  r.set_policy(std::string(5000, 'x'));
  s = update(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("policy: 5000 bytes exceed the limit of 256"));

  // A versions.json that serves nothing, written by hand: the restart says why.
  server_.reset();
  std::ofstream(fs::path(dir) / "versions.json") << R"({"unserved": [1, 2]})";
  start(options());
  grpc::ClientContext ctx;
  deadline(ctx);
  v1::ListModelsResponse models;
  ASSERT_TRUE(stub_->ListModels(&ctx, {}, &models).ok());
  ASSERT_EQ(models.models_size(), 1);
  EXPECT_EQ(models.models(0).state(), v1::MODEL_STATE_FAILED);
  EXPECT_THAT(models.models(0).error(), HasSubstr("versions.json: version policy latest serves none of the versions"));
}

// The integer fields of Classify, Generate and UpdateModelVersions at their types' limits: each
// answers a status of the client's (or OK), never INTERNAL, and a refusal names the field.
TEST_F(HardeningTest, RequestIntegersAtTheirTypesLimits) {
  publish_model_version((root_ / "models" / "generator").string(),
                        testing_support::untrained_generator_model().to_checkpoint());
  start(options());
  const auto expect_client_status = [](const grpc::Status& s, const std::string& field, const std::string& what) {
    EXPECT_NE(s.error_code(), grpc::StatusCode::INTERNAL) << what << ": " << s.error_message();
    EXPECT_NE(s.error_code(), grpc::StatusCode::UNKNOWN) << what << ": " << s.error_message();
    if (!s.ok() && !field.empty()) {
      EXPECT_THAT(s.error_message(), HasSubstr(field)) << what;
    }
  };
  for (const int64_t number :
       {std::numeric_limits<int64_t>::min(), int64_t{-1}, int64_t{0}, std::numeric_limits<int64_t>::max()}) {
    v1::ClassifyRequest c = carry();
    c.mutable_version()->set_number(number);
    expect_client_status(classify(c), number < 1 ? "version.number" : "version", "version.number");
    v1::GenerateRequest g = heavy(1, 0);
    g.mutable_version()->set_number(number);
    expect_client_status(generate(g), number < 1 ? "version.number" : "version", "generate version.number");
  }
  for (const uint32_t frames : {uint32_t{0}, uint32_t{1}, std::numeric_limits<uint32_t>::max()}) {
    v1::ClassifyRequest c = carry();
    c.mutable_sequences(0)->set_frames(frames);
    expect_client_status(classify(c), "sequences[0]", "frames " + std::to_string(frames));
  }
  for (const uint32_t count : {uint32_t{0}, uint32_t{9}, std::numeric_limits<uint32_t>::max()}) {
    expect_client_status(generate(heavy(count, 0)), "count", "count " + std::to_string(count));
  }
  v1::GenerateRequest seeded = heavy(2, 0);
  seeded.set_seed(std::numeric_limits<uint64_t>::max());  // seed + i wraps as unsigned: defined, and OK
  EXPECT_TRUE(generate(seeded).ok());
  for (const int64_t version :
       {std::numeric_limits<int64_t>::min(), int64_t{-1}, std::numeric_limits<int64_t>::max()}) {
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::UpdateModelVersionsRequest u;
    u.set_model("classifier-balance");
    (*u.mutable_set_labels())["stable"] = version;
    u.add_unserve(version);
    v1::UpdateModelVersionsResponse response;
    const grpc::Status s = stub_->UpdateModelVersions(&ctx, u, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << version;
    expect_client_status(s, version < 0 ? "set_labels[stable]" : "", "set_labels " + std::to_string(version));
  }
}

TEST_F(HardeningTest, GenerateRefusesARateTooLowForAMotion) {
  publish_model_version((root_ / "models" / "generator").string(),
                        testing_support::untrained_generator_model().to_checkpoint());
  start(options());
  const grpc::Status s = generate(heavy(1, 1e-300));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(),
              HasSubstr("output_frame_rate_hz: must be 0 (native) or in [10, 1000] Hz (got 1e-300)"));
  EXPECT_TRUE(generate(heavy(1, 10)).ok());
}

v1::GeneratorHyperparameters* as_generator(v1::TrainRequest& r) {
  r.set_target("generator");
  return r.mutable_generator();
}

// Every integer field of TrainRequest at its type's limits: a plan, or INVALID_ARGUMENT naming the
// field; never an overflow later.
TEST(TrainPlanLimitsTest, IntegerFieldsAtTheirTypesLimits) {
  const uint32_t u32[] = {0, 1, 12, 13, 14, 4096, 4097, 10000, 10001, 65536, 2147483647u, 2147483648u, 4294967295u};
  const uint64_t u64[] = {0,
                          1,
                          uint64_t{1} << 40,
                          (uint64_t{1} << 40) + 1,
                          9223372036854775807ull,
                          9223372036854775808ull,
                          18446744073709551615ull};
  using Setter = std::function<void(v1::TrainRequest&, uint64_t)>;
  const std::vector<std::pair<std::string, Setter>> fields32 = {
      {"simulated.participants", [](auto& r, uint64_t v) { r.mutable_simulated()->set_participants(v); }},
      {"classifier.epochs", [](auto& r, uint64_t v) { r.mutable_classifier()->set_epochs(v); }},
      {"classifier.batch_size", [](auto& r, uint64_t v) { r.mutable_classifier()->set_batch_size(v); }},
      {"classifier.augmentation_factor",
       [](auto& r, uint64_t v) { r.mutable_classifier()->set_augmentation_factor(v); }},
      {"classifier.patience", [](auto& r, uint64_t v) { r.mutable_classifier()->set_patience(v); }},
      {"classifier.held_out_participants",
       [](auto& r, uint64_t v) {
         r.mutable_classifier()->set_split("participants");
         r.mutable_classifier()->set_held_out_participants(v);
       }},
      {"generator.epochs", [](auto& r, uint64_t v) { as_generator(r)->set_epochs(v); }},
      {"generator.batch_size", [](auto& r, uint64_t v) { as_generator(r)->set_batch_size(v); }},
      {"generator.n_critic", [](auto& r, uint64_t v) { as_generator(r)->set_n_critic(v); }},
      {"generator.augmentation_factor", [](auto& r, uint64_t v) { as_generator(r)->set_augmentation_factor(v); }},
      {"generator.held_out_participants", [](auto& r, uint64_t v) { as_generator(r)->set_held_out_participants(v); }},
  };
  const std::vector<std::pair<std::string, Setter>> fields64 = {
      {"simulated.seed", [](auto& r, uint64_t v) { r.mutable_simulated()->set_seed(v); }},
      {"classifier.seed", [](auto& r, uint64_t v) { r.mutable_classifier()->set_seed(v); }},
      {"generator.seed", [](auto& r, uint64_t v) { as_generator(r)->set_seed(v); }},
      {"generator.max_critic_steps", [](auto& r, uint64_t v) { as_generator(r)->set_max_critic_steps(v); }},
  };
  const auto check = [](const std::string& field, const Setter& set, uint64_t v) {
    v1::TrainRequest r;
    if (r.target().empty()) r.set_target("balance");
    set(r, v);
    r.mutable_simulated();
    try {
      const TrainPlan plan = plan_training(r, "", "");
      EXPECT_GE(plan.epochs, 1) << field << " = " << v;
      if (!plan.generator && plan.run.split == SplitKind::kLeaveParticipantsOut) {
        EXPECT_GE(plan.run.held_out_participants, 1) << field << " = " << v;
        EXPECT_LT(plan.run.held_out_participants, plan.corpus.participants) << field << " = " << v;
      }
    } catch (const RequestError& e) {
      EXPECT_EQ(e.status().error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << " = " << v;
      EXPECT_THAT(e.status().error_message(), HasSubstr(field)) << field << " = " << v;
    }
  };
  for (const auto& [field, set] : fields32)
    for (uint32_t v : u32) check(field, set, v);
  for (const auto& [field, set] : fields64)
    for (uint64_t v : u64) check(field, set, v);
}

}  // namespace
}  // namespace motion::server
