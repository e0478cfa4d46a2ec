#include "client/connection.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

// Parses the global options as motionctl does.
void parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());
  app.parse(args);
}

TEST(Connection, TokenFileIsReadOnceWithoutTrailingSpaceOrCR) {
  const auto path = std::filesystem::temp_directory_path() / "motionctl_connection_test_token";
  std::ofstream(path) << "s3cret \r\nsecond line\n";
  CLI::App app;
  Connection c;
  c.add_options(app);
  parse(app, {"--token-file", path.string()});
  EXPECT_EQ(c.bearer(), "s3cret");
  std::filesystem::remove(path);
  EXPECT_EQ(c.bearer(), "s3cret");  // not read again
}

TEST(Connection, TokenBeatsTokenFileAndAMissingFileIsAnError) {
  CLI::App app;
  Connection c;
  c.add_options(app);
  parse(app, {"--token", "abc", "--token-file", "/nonexistent/token"});
  EXPECT_EQ(c.bearer(), "abc");
  CLI::App other;
  Connection missing;
  missing.add_options(other);
  parse(other, {"--token-file", "/nonexistent/token"});
  EXPECT_THROW(missing.bearer(), std::runtime_error);
}

TEST(Connection, DeadlineGivenOnlyWhenOnTheCommandLine) {
  CLI::App app;
  Connection c;
  c.add_options(app);
  parse(app, {});
  EXPECT_FALSE(c.deadline_given());
  CLI::App other;
  Connection given;
  given.add_options(other);
  parse(other, {"--deadline", "5"});
  EXPECT_TRUE(given.deadline_given());
  CLI::App bad;
  Connection negative;
  negative.add_options(bad);
  EXPECT_THROW(parse(bad, {"--deadline", "-1"}), CLI::ValidationError);
}

TEST(Connection, AMissingCaFileIsAnError) {
  CLI::App app;
  Connection c;
  c.add_options(app);
  parse(app, {"--ca", "/nonexistent/ca.pem"});
  EXPECT_THROW(c.channel(), std::runtime_error);
}

TEST(Connection, RetryServiceConfigRetriesUnavailableButNotTrain) {
  const nlohmann::json config = nlohmann::json::parse(retry_service_config());
  const nlohmann::json& all = config.at("methodConfig").at(0);
  EXPECT_EQ(all.at("name").at(0).at("service"), "motion.v1.MotionService");
  EXPECT_FALSE(all.at("name").at(0).contains("method"));
  EXPECT_EQ(all.at("retryPolicy").at("retryableStatusCodes"), nlohmann::json::array({"UNAVAILABLE"}));
  EXPECT_GE(all.at("retryPolicy").at("maxAttempts"), 2);
  const nlohmann::json& train = config.at("methodConfig").at(1);
  EXPECT_EQ(train.at("name").at(0).at("method"), "Train");
  EXPECT_FALSE(train.contains("retryPolicy"));
}

// Generate answers UNAVAILABLE `failures` times, then OK; counts the calls it got.
class FlakyService final : public motion::v1::MotionService::Service {
 public:
  explicit FlakyService(int failures) : failures_(failures) {}
  grpc::Status Generate(grpc::ServerContext*, const motion::v1::GenerateRequest*,
                        motion::v1::GenerateResponse* response) override {
    if (calls_++ < failures_) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "replica stopping");
    response->set_model_name("flaky");
    return grpc::Status::OK;
  }
  int calls() const { return calls_; }

 private:
  const int failures_;
  std::atomic<int> calls_{0};
};

// Calls Generate once through motionctl's channel (with `extra` global options) on `service`.
grpc::Status generate_once(FlakyService& service, const std::vector<std::string>& extra = {}) {
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  const std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  CLI::App app;
  Connection c;
  c.add_options(app);
  std::vector<std::string> args = {"--addr", "127.0.0.1:" + std::to_string(port), "--deadline", "20"};
  args.insert(args.end(), extra.begin(), extra.end());
  parse(app, args);
  auto stub = motion::v1::MotionService::NewStub(c.channel());
  grpc::ClientContext ctx;
  c.prepare(ctx);
  motion::v1::GenerateResponse response;
  const grpc::Status status = stub->Generate(&ctx, motion::v1::GenerateRequest(), &response);
  server->Shutdown();
  return status;
}

TEST(Connection, ACallThatEndsUnavailableIsRetried) {
  FlakyService twice(2);
  EXPECT_TRUE(generate_once(twice).ok());
  EXPECT_EQ(twice.calls(), 3);
  FlakyService always(100);
  EXPECT_EQ(generate_once(always).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(always.calls(), 5);  // maxAttempts
  FlakyService once(1);
  EXPECT_EQ(generate_once(once, {"--no-retry"}).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(once.calls(), 1);
}

}  // namespace
}  // namespace motion::client
