// Generate's dynamic batching: a motion generated in a batch is bit-identical
// to the same request run alone (the backend, and the server end to end);
// versions.json's batching overrides the server's default; the batch size,
// queue and compute histograms; bad input is refused before it batches; a
// cancelled request or one past its deadline leaves its batch without
// harming the others.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "core/generate/generator_model.h"
#include "core/io/model_repository.h"
#include "core/io/version_policy.h"
#include "server/generator_backend.h"
#include "server/request_queue_blocker_test_support.h"
#include "server/server.h"
#include "tests/support/generator_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

const GeneratorModel& test_generator_model() {
  static const GeneratorModel model = testing_support::untrained_generator_model(GanVariant::kWganGp, 5, 1);
  return model;
}

GenerationRequest engine_request(const std::string& weight, uint64_t seed, uint32_t count) {
  GenerationRequest r;
  r.labels = {{"weight", weight}, {"balance", "balanced"}};
  r.seed = seed;
  r.count = count;
  return r;
}

void expect_same_bits(const std::vector<GeneratedSequence>& a, const std::vector<GeneratedSequence>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].trial.id, b[i].trial.id);
    ASSERT_EQ(a[i].trial.positions.size(), b[i].trial.positions.size());
    EXPECT_EQ(std::memcmp(a[i].trial.positions.data(), b[i].trial.positions.data(),
                          a[i].trial.positions.size() * sizeof(double)),
              0)
        << "motion " << i;
    EXPECT_EQ(std::memcmp(&a[i].duration_s, &b[i].duration_s, sizeof(double)), 0) << "motion " << i;
  }
}

TEST(GenerateBatchTest, ABatchedMotionIsBitIdenticalToItsRequestRunAlone) {
  const auto backend =
      make_generator_backend("generator-cond", 1, std::make_shared<const GeneratorModel>(test_generator_model()));
  std::vector<GenerationRequest> requests = {engine_request("heavy", 1, 1), engine_request("heaviest", 2, 3),
                                             engine_request("heavier", 1, 1), engine_request("heavy", 99, 2)};
  requests[3].place = true;
  requests[3].bowl_start_x_m = 2.0;
  requests[3].facing_rad = 0.5;
  std::vector<const GenerationRequest*> all;
  for (const auto& r : requests) all.push_back(&r);
  const auto batched = backend->generate_batch(all);
  ASSERT_EQ(batched.size(), requests.size());
  for (std::size_t q = 0; q < requests.size(); ++q) expect_same_bits(batched[q], backend->generate(requests[q]));
  // And in a batch of another size and order.
  const auto pair = backend->generate_batch({&requests[3], &requests[1]});
  expect_same_bits(pair[0], batched[3]);
  expect_same_bits(pair[1], batched[1]);
}

// The value of the sample line that starts with `series` (name{labels}), or NaN.
double sample(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  }
  return NAN;
}

v1::GenerateRequest heavy_balanced(uint64_t seed, uint32_t count = 1) {
  v1::GenerateRequest r;
  (*r.mutable_labels())["weight"] = "heavy";
  (*r.mutable_labels())["balance"] = "balanced";
  r.set_seed(seed);
  r.set_count(count);
  return r;
}

// An asynchronous Generate (the client's callback API); wait() returns its status.
struct AsyncGenerate {
  grpc::ClientContext ctx;
  v1::GenerateRequest request;
  v1::GenerateResponse response;
  std::promise<grpc::Status> promise;
  std::future<grpc::Status> done = promise.get_future();
  AsyncGenerate(v1::MotionService::Stub& stub, v1::GenerateRequest r, std::chrono::milliseconds timeout = 20s)
      : request(std::move(r)) {
    ctx.set_deadline(std::chrono::system_clock::now() + timeout);
    stub.async()->Generate(&ctx, &request, &response, [this](grpc::Status s) { promise.set_value(std::move(s)); });
  }
  grpc::Status wait() { return done.get(); }
};

class GenerateBatchingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_batching_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    publish_model_version(generator_dir(), test_generator_model().to_checkpoint());
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(root_);
  }
  std::string generator_dir() const { return (root_ / "generator-cond").string(); }

  void start(uint32_t max_batch, std::chrono::microseconds delay, std::function<bool()> more_coming = {}) {
    server_.reset();
    ServerOptions o;
    o.listen = "";
    o.service.model_root = root_.string();
    o.service.request_workers = 2;  // one holds a batch open, the other adds to it
    o.service.batching = {max_batch, delay};
    o.service.batch_more_coming_for_testing = std::move(more_coming);
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  std::string metrics() const { return server_->metrics().serialize(); }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

TEST_F(GenerateBatchingTest, ConcurrentCallsRunAsOneBatchAndAnswerWhatTheyWouldAlone) {
  // The model's versions.json batches four motions and waits long for them: three calls of four motions make one batch.
  VersionConfig config;
  config.batching.max_batch = 4;
  config.batching.max_delay_us = 100000;
  write_version_config(generator_dir(), config);
  start(1, 0us);
  QueueBlocker blocker(*server_->service().request_queue());  // until all three wait in the queue
  std::vector<std::unique_ptr<AsyncGenerate>> calls;
  calls.push_back(std::make_unique<AsyncGenerate>(*stub_, heavy_balanced(1, 2)));
  calls.push_back(std::make_unique<AsyncGenerate>(*stub_, heavy_balanced(2)));
  calls.push_back(std::make_unique<AsyncGenerate>(*stub_, heavy_balanced(3)));
  while (server_->service().request_queue()->waiting() < 3) std::this_thread::yield();
  blocker.release();
  for (auto& c : calls) ASSERT_TRUE(c->wait().ok());
  const std::string batched = metrics();
  EXPECT_EQ(sample(batched, "motion_batch_size_count{method=\"Generate\"}"), 1);
  EXPECT_EQ(sample(batched, "motion_batch_size_sum{method=\"Generate\"}"), 4);
  EXPECT_EQ(sample(batched, "motion_request_queue_seconds_count{method=\"Generate\"}"), 3);
  EXPECT_EQ(sample(batched, "motion_request_compute_seconds_count{method=\"Generate\"}"), 3);
  // The same requests with batching off, one at a time.
  fs::remove(fs::path(generator_dir()) / kVersionConfigFileName);
  start(1, 0us);
  for (auto& c : calls) {
    AsyncGenerate alone(*stub_, c->request);
    ASSERT_TRUE(alone.wait().ok());
    EXPECT_EQ(alone.response.SerializeAsString(), c->response.SerializeAsString()) << c->request.seed();
  }
  EXPECT_EQ(sample(metrics(), "motion_batch_size_count{method=\"Generate\"}"), 3);
}

TEST_F(GenerateBatchingTest, CallsWithAnotherRateOrTruncationRunInTheirOwnBatch) {
  start(8, 100000us);
  QueueBlocker blocker(*server_->service().request_queue());
  v1::GenerateRequest truncated = heavy_balanced(2);
  truncated.set_truncation(0.5000001);
  v1::GenerateRequest other_truncation = heavy_balanced(3);
  other_truncation.set_truncation(0.5);
  v1::GenerateRequest resampled = heavy_balanced(4);
  resampled.set_output_frame_rate_hz(60);
  AsyncGenerate a(*stub_, heavy_balanced(1)), b(*stub_, truncated), c(*stub_, other_truncation), d(*stub_, resampled);
  while (server_->service().request_queue()->waiting() < 4) std::this_thread::yield();
  blocker.release();
  for (AsyncGenerate* call : {&a, &b, &c, &d}) ASSERT_TRUE(call->wait().ok());
  EXPECT_EQ(sample(metrics(), "motion_batch_size_count{method=\"Generate\"}"), 4);
  // Each as it is alone.
  start(1, 0us);
  for (AsyncGenerate* call : {&a, &b, &c, &d}) {
    AsyncGenerate alone(*stub_, call->request);
    ASSERT_TRUE(alone.wait().ok());
    EXPECT_EQ(alone.response.SerializeAsString(), call->response.SerializeAsString());
  }
}

TEST_F(GenerateBatchingTest, BadInputIsRefusedBeforeItJoinsABatch) {
  start(8, 100000us);
  v1::GenerateRequest bad = heavy_balanced(1);
  (*bad.mutable_labels())["weight"] = "feather";
  AsyncGenerate call(*stub_, bad);
  const grpc::Status s = call.wait();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("labels[weight]"));
  EXPECT_TRUE(std::isnan(sample(metrics(), "motion_batch_size_count{method=\"Generate\"}")));
}

TEST_F(GenerateBatchingTest, CancelledAndExpiredCallsLeaveTheirBatchWithoutHarmingTheOthers) {
  // As if more requests were always on their way: the batch of the three waits out its delay.
  start(8, 400000us, [] { return true; });
  QueueBlocker blocker(*server_->service().request_queue());
  AsyncGenerate kept(*stub_, heavy_balanced(1));
  AsyncGenerate cancelled(*stub_, heavy_balanced(2));
  AsyncGenerate expired(*stub_, heavy_balanced(3), 100ms);
  while (server_->service().request_queue()->waiting() < 3) std::this_thread::yield();
  blocker.release();
  while (server_->service().request_queue()->waiting() > 0) std::this_thread::yield();
  std::this_thread::sleep_for(20ms);  // all three wait in the open batch
  cancelled.ctx.TryCancel();
  EXPECT_EQ(cancelled.wait().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(expired.wait().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  const grpc::Status s = kept.wait();
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(kept.response.sequences_size(), 1);
  // The server answered the two without generating them: the batch ran one motion.
  std::string m = metrics();
  for (auto start = std::chrono::steady_clock::now();
       sample(m,
              "grpc_server_handled_total{grpc_code=\"DeadlineExceeded\",grpc_method=\"Generate\","
              "grpc_service=\"motion.v1.MotionService\",grpc_type=\"unary\"}") != 1 &&
       std::chrono::steady_clock::now() - start < 5s;
       m = metrics()) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(sample(m, "motion_batch_size_sum{method=\"Generate\"}"), 1);
  EXPECT_EQ(sample(m, "motion_generated_sequences_total"), 1);
  EXPECT_THAT(m, HasSubstr("grpc_server_handled_total{grpc_code=\"Canceled\",grpc_method=\"Generate\""));
}

}  // namespace
}  // namespace motion::server
