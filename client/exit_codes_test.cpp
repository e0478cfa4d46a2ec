#include "client/exit_codes.h"

#include <gtest/gtest.h>

namespace motion::client {
namespace {

TEST(ExitCodes, EachStatusClassHasItsCode) {
  EXPECT_EQ(exit_code(grpc::Status::OK), kOk);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::UNAVAILABLE, "")), kUnavailable);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "")), kUnavailable);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "")), kInvalidArgument);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::OUT_OF_RANGE, "")), kInvalidArgument);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, "")), kFailedPrecondition);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::PERMISSION_DENIED, "")), kUnauthenticated);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "")), kResourceExhausted);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::NOT_FOUND, "")), kNotFound);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::CANCELLED, "")), kCancelled);
  EXPECT_EQ(exit_code(grpc::Status(grpc::StatusCode::INTERNAL, "")), kInternal);
}

TEST(ExitCodes, ReportPrintsTheCodeAndTheServersMessage) {
  testing::internal::CaptureStderr();
  const int rc = report(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "sequences[0].frames: at most 36000"));
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, kInvalidArgument);
  EXPECT_EQ(printed, "motionctl: invalid argument: sequences[0].frames: at most 36000\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(report(grpc::Status::OK), kOk);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace motion::client
