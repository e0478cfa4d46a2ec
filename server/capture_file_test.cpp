// Classify of capture files (Sequence.file): a C3D (float and integer
// storage) and a Vicon CSV of a carry answer as its positions do; a field set
// beside the file, an unknown format, a malformed file, a file too large for
// the memory budget, a sampled window or a stream with a file are refused
// with INVALID_ARGUMENT naming the field.
#include "server/capture_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/vicon_csv.h"
#include "server/convert.h"
#include "server/server.h"
#include "tests/support/classifier_fixtures.h"
#include "tests/support/tracker_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

v1::Sequence file_sequence(const std::string& format, std::string content) {
  v1::Sequence s;
  s.set_id("carry");
  s.mutable_file()->set_format(format);
  s.mutable_file()->set_content(std::move(content));
  return s;
}

std::string c3d_of(const Trial& t, C3dStorage storage) {
  C3dWriteOptions o;
  o.storage = storage;
  return write_c3d(t, o);
}

std::string csv_of(const Trial& t) {
  std::ostringstream out;
  write_vicon_csv(out, t);
  return out.str();
}

class CaptureFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_capture_file_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    publish_model_version((root_ / "classifier-balance").string(),
                          testing_support::fitted_classifier(Task::kBalance, 3).to_checkpoint());
    ServerOptions o;
    o.listen = "";  // in-process only
    o.service.model_root = root_.string();
    o.service.limits.max_frames = 2000;
    o.service.limits.max_request_memory_bytes = uint64_t{8} << 20;
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(root_);
  }

  grpc::Status classify(const v1::ClassifyRequest& request, v1::ClassifyResponse* response = nullptr) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    v1::ClassifyResponse unused;
    return stub_->Classify(&ctx, request, response ? response : &unused);
  }
  grpc::Status classify_one(const v1::Sequence& s, v1::ClassifyResponse* response = nullptr) {
    v1::ClassifyRequest r;
    *r.add_sequences() = s;
    return classify(r, response);
  }
  static void expect_invalid(const grpc::Status& s, const std::string& text) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr(text));
  }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

TEST_F(CaptureFileTest, FilesAnswerAsTheirPositionsDo) {
  const Trial carry = make_synthetic_carry();
  v1::ClassifyResponse expected;
  ASSERT_TRUE(classify_one(to_sequence(carry), &expected).ok());
  const double p = expected.results(0).results(0).probabilities(0);
  for (const auto& [name, sequence] : std::vector<std::pair<std::string, v1::Sequence>>{
           {"c3d float", file_sequence("c3d", c3d_of(carry, C3dStorage::kFloat))},
           {"c3d integer", file_sequence("c3d", c3d_of(carry, C3dStorage::kInteger))},
           {"vicon-csv", file_sequence("vicon-csv", csv_of(carry))}}) {
    v1::ClassifyResponse answer;
    const grpc::Status s = classify_one(sequence, &answer);
    ASSERT_TRUE(s.ok()) << name << ": " << s.error_message();
    EXPECT_EQ(answer.results(0).id(), "carry");
    EXPECT_EQ(answer.results(0).results(0).label(), expected.results(0).results(0).label()) << name;
    EXPECT_NEAR(answer.results(0).results(0).probabilities(0), p, 1e-3) << name;
  }
  // A tracker's file, its points named by the set: read as the tracker's sequence is.
  v1::Sequence tracker = to_sequence(testing_support::kinect_joints_from_markers(carry));
  tracker.set_point_set("kinect-v2");
  v1::ClassifyResponse from_positions, from_file;
  ASSERT_TRUE(classify_one(tracker, &from_positions).ok());
  v1::Sequence file =
      file_sequence("c3d", c3d_of(testing_support::kinect_joints_from_markers(carry), C3dStorage::kFloat));
  file.set_point_set("kinect-v2");
  const grpc::Status s = classify_one(file, &from_file);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_NEAR(from_file.results(0).results(0).probabilities(0), from_positions.results(0).results(0).probabilities(0),
              1e-3);
}

TEST_F(CaptureFileTest, MalformedFilesAndFieldsAreRefusedNamingTheField) {
  const Trial carry = make_synthetic_carry();
  const std::string c3d = c3d_of(carry, C3dStorage::kFloat);
  expect_invalid(classify_one(file_sequence("c3d", c3d.substr(0, 700))),
                 "sequences[0].file.content: not a readable c3d");
  expect_invalid(classify_one(file_sequence("c3d", std::string(4096, 'x'))),
                 "sequences[0].file.content: not a readable");
  expect_invalid(classify_one(file_sequence("vicon-csv", "Trajectories\n100\n\n")), "sequences[0].file.content");
  expect_invalid(classify_one(file_sequence("c3d", "")), "sequences[0].file.content: empty");
  expect_invalid(classify_one(file_sequence("trc", c3d)),
                 "sequences[0].file.format: unknown format 'trc' (c3d, vicon-csv)");

  v1::Sequence both = file_sequence("c3d", c3d);
  both.set_frame_rate_hz(100);
  expect_invalid(classify_one(both), "sequences[0].frame_rate_hz: must be unset when sequences[0].file is given");
  both = file_sequence("c3d", c3d);
  both.add_positions(0.0f);
  expect_invalid(classify_one(both), "sequences[0].positions: must be unset");
  both = file_sequence("c3d", c3d);
  both.set_point_set("kinect-v2");  // a markers file is not a tracker's: its points are not the set's
  expect_invalid(classify_one(both), "sequences[0]");

  v1::ClassifyRequest window;
  window.set_input_kind(v1::INPUT_KIND_SAMPLED_WINDOW);
  *window.add_sequences() = file_sequence("c3d", c3d);
  expect_invalid(classify(window), "sequences[0].file: a sampled window is sent as positions");
}

TEST_F(CaptureFileTest, AFileIsCountedAgainstTheMemoryBudgetBeforeItIsRead) {
  // 8 MiB budget / 24 bytes per file byte: a file of 400 kB is refused unread (it is not even C3D).
  const grpc::Status s = classify_one(file_sequence("c3d", std::string(400'000, '\0')));
  expect_invalid(s, "sequences[0].file.content: the request would need up to");
  EXPECT_THAT(s.error_message(), HasSubstr("per-request memory budget"));
}

TEST_F(CaptureFileTest, ATrialPastTheLimitsIsRefused) {
  SyntheticCarryOptions o;
  o.duration_s = 21;  // over the limit of 2,000 frames, its integer C3D within the budget
  const Trial longer = make_synthetic_carry(o);
  expect_invalid(classify_one(file_sequence("c3d", c3d_of(longer, C3dStorage::kInteger))),
                 "sequences[0].file: " + std::to_string(longer.frames) + " frames exceed the limit of 2000");
  ASSERT_GT(longer.frames, 2000);
}

}  // namespace
}  // namespace motion::server
