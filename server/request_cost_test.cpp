#include "server/request_cost.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/mocap/naming/markers.h"
#include "server/convert.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

using ::testing::HasSubstr;

// A response as Generate builds it: `count` motions of `frames` frames.
v1::GenerateResponse response_of(uint32_t count, int64_t frames) {
  v1::GenerateResponse r;
  for (uint32_t i = 0; i < count; ++i) {
    Trial t = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, frames, 1000.0);
    t.id = "generated-" + std::to_string(1000000 + i);
    for (double& v : t.positions) v = 1.25;
    *r.add_sequences() = to_sequence(t);
    r.add_durations_s(1.5);
  }
  r.set_model_name("generator-cond");
  r.set_model_version(12);
  return r;
}

TEST(RequestCostTest, GenerateResponseBoundIsAnUpperBoundWithinAFewPercent) {
  for (const auto& [count, frames] :
       std::vector<std::pair<uint32_t, int64_t>>{{1, 32}, {7, 32}, {3, 5001}, {64, 101}}) {
    const uint64_t actual = response_of(count, frames).ByteSizeLong();
    const RequestCost cost = generate_cost(count, frames, 0);
    EXPECT_GE(cost.response_bytes, actual) << count << " x " << frames;
    EXPECT_LE(static_cast<double>(cost.response_bytes), 1.1 * static_cast<double>(actual) + 512)
        << count << " x " << frames;
    EXPECT_GT(cost.memory_bytes, cost.response_bytes);
  }
}

TEST(RequestCostTest, RefusalNamesTheFieldsTheFigureAndTheLimit) {
  Limits limits;
  // The request: 1024 motions at 1000 Hz of up to 5 s each.
  const RequestCost big = generate_cost(1024, 5001, 1000);
  try {
    check_cost(big, limits);
    ADD_FAILURE() << "not refused";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(e.what(), HasSubstr("count x output_frame_rate_hz: the response would be up to"));
    EXPECT_THAT(e.what(), HasSubstr("count 1024 x up to 5001 frames at 1000 Hz"));
    EXPECT_THAT(e.what(), HasSubstr("message limit of 16777216 bytes (--max-message-bytes)"));
  }
  limits.max_message_bytes = uint64_t{1} << 40;
  limits.max_request_memory_bytes = uint64_t{64} << 20;
  try {
    check_cost(big, limits);
    ADD_FAILURE() << "not refused";
  } catch (const RequestError& e) {
    EXPECT_THAT(e.what(), HasSubstr("per-request memory budget of 64 MiB (--max-request-memory-mib)"));
  }
  EXPECT_NO_THROW(check_cost(generate_cost(1024, 32, 0), Limits{}));  // native frames fit
}

TEST(RequestCostTest, ClassifyMemoryIsSetByTheLargestSequence) {
  v1::ClassifyRequest request;
  request.add_sequences()->set_frames(10);
  v1::Sequence* big = request.add_sequences();
  big->set_frames(100000);
  big->mutable_positions()->Resize(100000 * 48, 0.0f);
  const RequestCost cost = classify_cost(request);
  EXPECT_EQ(cost.fields, "sequences[1].frames");
  EXPECT_EQ(cost.memory_bytes, uint64_t{100000} * 48 * 8 * 4);
  Limits limits;
  limits.max_request_memory_bytes = 100 << 20;
  EXPECT_THROW(check_cost(cost, limits), RequestError);
  EXPECT_NO_THROW(check_cost(cost, Limits{}));
}

TEST(RequestCostTest, ResponseSizeStatusIsWhatTheClientWouldGet) {
  Limits limits;
  limits.max_message_bytes = 4096;
  EXPECT_TRUE(response_size_status(response_of(1, 10), limits).ok());
  const grpc::Status s = response_size_status(response_of(4, 32), limits);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("exceeds the message limit of 4096 bytes"));
}

}  // namespace
}  // namespace motion::server
