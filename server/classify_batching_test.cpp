// Classify's dynamic batching: concurrent calls for the same models run as one
// batch and each answer is, byte for byte, what the call gets alone; the
// batch size histogram counts sequences; bad input is refused before it
// batches; a cancelled call leaves its batch without harming the others.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <future>
#include <sstream>
#include <thread>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "server/convert.h"
#include "server/request_queue_blocker_test_support.h"
#include "server/server.h"
#include "tests/support/classifier_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

// The value of the sample line that starts with `series` (name{labels}), or NaN.
double sample(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  }
  return NAN;
}

v1::ClassifyRequest carries(std::initializer_list<uint64_t> seeds) {
  v1::ClassifyRequest r;
  for (const uint64_t seed : seeds) {
    SyntheticCarryOptions o;
    o.seed = seed;
    o.noise_m = 0.01;
    *r.add_sequences() = to_sequence(make_synthetic_carry(o));
  }
  return r;
}

struct AsyncClassify {
  grpc::ClientContext ctx;
  v1::ClassifyRequest request;
  v1::ClassifyResponse response;
  std::promise<grpc::Status> promise;
  std::future<grpc::Status> done = promise.get_future();
  AsyncClassify(v1::MotionService::Stub& stub, v1::ClassifyRequest r) : request(std::move(r)) {
    ctx.set_deadline(std::chrono::system_clock::now() + 20s);
    stub.async()->Classify(&ctx, &request, &response, [this](grpc::Status s) { promise.set_value(std::move(s)); });
  }
  grpc::Status wait() { return done.get(); }
};

class ClassifyBatchingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_classify_batching_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    publish_model_version((root_ / "classifier-balance").string(),
                          testing_support::fitted_classifier(Task::kBalance, 3).to_checkpoint());
    publish_model_version((root_ / "classifier-weight").string(),
                          testing_support::fitted_classifier(Task::kWeight, 4).to_checkpoint());
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(root_);
  }
  void start(uint32_t max_batch, std::chrono::microseconds delay, std::function<bool()> more_coming = {}) {
    server_.reset();
    ServerOptions o;
    o.listen = "";
    o.service.model_root = root_.string();
    o.service.request_workers = 2;
    o.service.batching = {max_batch, delay};
    o.service.batch_more_coming_for_testing = std::move(more_coming);
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  RequestQueue& queue() { return *server_->service().request_queue(); }
  std::string metrics() const { return server_->metrics().serialize(); }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

TEST_F(ClassifyBatchingTest, ConcurrentCallsRunAsOneBatchAndAnswerWhatTheyWouldAlone) {
  start(4, 100000us);
  QueueBlocker blocker(queue());
  std::vector<std::unique_ptr<AsyncClassify>> calls;
  calls.push_back(std::make_unique<AsyncClassify>(*stub_, carries({1, 2})));
  calls.push_back(std::make_unique<AsyncClassify>(*stub_, carries({3})));
  calls.push_back(std::make_unique<AsyncClassify>(*stub_, carries({4})));
  while (queue().waiting() < 3) std::this_thread::yield();
  blocker.release();
  for (auto& c : calls) {
    const grpc::Status s = c->wait();
    ASSERT_TRUE(s.ok()) << s.error_message();
    ASSERT_EQ(c->response.results(0).results_size(), 2);  // both tasks
  }
  const std::string batched = metrics();
  EXPECT_EQ(sample(batched, "motion_batch_size_count{method=\"Classify\"}"), 1);
  EXPECT_EQ(sample(batched, "motion_batch_size_sum{method=\"Classify\"}"), 4);
  start(1, 0us);
  for (auto& c : calls) {
    AsyncClassify alone(*stub_, c->request);
    ASSERT_TRUE(alone.wait().ok());
    EXPECT_EQ(alone.response.SerializeAsString(), c->response.SerializeAsString());
  }
  EXPECT_EQ(sample(metrics(), "motion_batch_size_count{method=\"Classify\"}"), 3);
}

TEST_F(ClassifyBatchingTest, BadInputIsRefusedBeforeItJoinsABatch) {
  start(8, 100000us);
  AsyncClassify empty(*stub_, v1::ClassifyRequest());
  const grpc::Status s = empty.wait();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("sequences: at least one sequence"));
  v1::ClassifyRequest unknown = carries({1});
  unknown.add_tasks("colour");
  EXPECT_EQ(AsyncClassify(*stub_, unknown).wait().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(std::isnan(sample(metrics(), "motion_batch_size_count{method=\"Classify\"}")));
}

TEST_F(ClassifyBatchingTest, ACancelledCallLeavesItsBatchWithoutHarmingTheOthers) {
  start(8, 400000us, [] { return true; });  // the batch waits out its delay
  QueueBlocker blocker(queue());
  AsyncClassify kept(*stub_, carries({1}));
  AsyncClassify cancelled(*stub_, carries({2}));
  while (queue().waiting() < 2) std::this_thread::yield();
  blocker.release();
  while (queue().waiting() > 0) std::this_thread::yield();
  std::this_thread::sleep_for(20ms);
  cancelled.ctx.TryCancel();
  EXPECT_EQ(cancelled.wait().error_code(), grpc::StatusCode::CANCELLED);
  const grpc::Status s = kept.wait();
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(kept.response.results_size(), 1);
  const std::string m = metrics();
  EXPECT_EQ(sample(m, "motion_batch_size_sum{method=\"Classify\"}"), 1);
  EXPECT_EQ(sample(m, "motion_classified_sequences_total"), 1);
  EXPECT_THAT(m, HasSubstr("grpc_server_handled_total{grpc_code=\"Canceled\",grpc_method=\"Classify\""));
}

}  // namespace
}  // namespace motion::server
