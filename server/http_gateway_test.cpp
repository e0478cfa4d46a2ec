// The HTTP/JSON API against a live in-process motiond: every RPC but Train
// answers over HTTP what it answers over gRPC for the same request; statuses
// map as Google's API design guide maps them with a {code, status, message}
// body; the token, content types and malformed JSON are refused; the
// OpenAPI document describes every route and each answers as documented.
#include "server/http_gateway.h"

#include <gmock/gmock.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <thread>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "server/convert.h"
#include "server/server.h"
#include "tests/support/classifier_fixtures.h"
#include "tests/support/generator_fixtures.h"

// After Eigen: the C library headers cpp-httplib includes define names that Eigen uses.
#include <httplib.h>

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using google::protobuf::util::MessageDifferencer;
using ::testing::HasSubstr;

std::string to_json(const google::protobuf::Message& m) {
  std::string out;
  EXPECT_TRUE(google::protobuf::util::MessageToJsonString(m, &out).ok());
  return out;
}

template <class Message>
Message from_json(const std::string& text) {
  Message m;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &m);
  EXPECT_TRUE(status.ok()) << status.message() << " in " << text.substr(0, 200);
  return m;
}

class HttpGatewayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_http_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    publish_model_version((root_ / "classifier-balance").string(),
                          testing_support::fitted_classifier(Task::kBalance, 3).to_checkpoint());
    publish_model_version((root_ / "generator").string(), testing_support::untrained_generator_model().to_checkpoint());
  }
  void TearDown() override {
    client_.reset();
    if (server_) server_->shutdown(std::chrono::milliseconds(2000));
    server_.reset();
    fs::remove_all(root_);
  }
  void start(const std::string& token = "") {
    ServerOptions o;
    o.listen = "";
    o.http_listen = "127.0.0.1:0";
    o.service.model_root = root_.string();
    o.service.auth_token = token;
    o.service.insecure_admin = token.empty();
    server_ = std::make_unique<MotionServer>(o);
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(60, 0);
  }
  httplib::Result post(const std::string& path, const std::string& body, const std::string& type = "application/json",
                       const httplib::Headers& headers = {}) {
    return client_->Post(path.c_str(), headers, body, type.c_str());
  }
  static v1::GenerateRequest heavy() {
    v1::GenerateRequest r;
    (*r.mutable_labels())["weight"] = "heavy";
    (*r.mutable_labels())["balance"] = "balanced";
    r.set_count(2);
    r.set_seed(42);
    return r;
  }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpGatewayTest, EveryRpcButTrainAnswersAsOverGrpc) {
  start();
  v1::ClassifyRequest classify;
  *classify.add_sequences() = to_sequence(make_synthetic_carry());
  {
    grpc::ClientContext ctx;
    v1::ClassifyResponse expected;
    ASSERT_TRUE(stub_->Classify(&ctx, classify, &expected).ok());
    const auto r = post("/v1/classify", to_json(classify));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_TRUE(MessageDifferencer::Equals(from_json<v1::ClassifyResponse>(r->body), expected));
  }
  {
    grpc::ClientContext ctx;
    v1::GenerateResponse expected;
    ASSERT_TRUE(stub_->Generate(&ctx, heavy(), &expected).ok());
    const auto r = post("/v1/generate", to_json(heavy()));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(from_json<v1::GenerateResponse>(r->body).SerializeAsString(), expected.SerializeAsString());
  }
  {
    grpc::ClientContext ctx;
    v1::ListModelsResponse expected;
    ASSERT_TRUE(stub_->ListModels(&ctx, {}, &expected).ok());
    const auto r = client_->Get("/v1/models");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_TRUE(MessageDifferencer::Equals(from_json<v1::ListModelsResponse>(r->body), expected));
  }
  {
    const auto r = post("/v1/models:reload", "");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(from_json<v1::ReloadModelsResponse>(r->body).models_size(), 2);
  }
  {
    const auto r =
        client_->Put("/v1/models/classifier-balance/versions", R"({"setLabels": {"stable": "1"}})", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(from_json<v1::UpdateModelVersionsResponse>(r->body).model().version_labels().at("stable"), 1);
  }
}

TEST_F(HttpGatewayTest, AStreamInOneRequestGivesTheStreamsEvents) {
  start();
  SyntheticCarryOptions o;
  o.duration_s = 6;
  const Trial t = make_synthetic_carry(o);
  v1::ClassifyStreamChunks chunks;
  for (int64_t f = 0; f < t.frames; f += 100) {
    Trial part = Trial::empty(t.marker_names, std::min<int64_t>(100, t.frames - f), t.frame_rate_hz);
    std::copy(t.positions.begin() + f * 48, t.positions.begin() + (f + part.frames) * 48, part.positions.begin());
    v1::ClassifyStreamRequest* c = chunks.add_chunks();
    *c->mutable_sequence() = to_sequence(part);
    if (f > 0) {
      c->mutable_sequence()->clear_marker_names();
      c->mutable_sequence()->set_frame_rate_hz(0);
    }
  }
  v1::ClassifyStreamEvents expected;
  {
    grpc::ClientContext ctx;
    auto stream = stub_->ClassifyStream(&ctx);
    for (const auto& c : chunks.chunks()) ASSERT_TRUE(stream->Write(c));
    stream->WritesDone();
    v1::ClassifyStreamEvent e;
    while (stream->Read(&e)) *expected.add_events() = e;
    ASSERT_TRUE(stream->Finish().ok());
  }
  const auto r = post("/v1/classify:stream", to_json(chunks));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  const auto events = from_json<v1::ClassifyStreamEvents>(r->body);
  ASSERT_EQ(events.events_size(), expected.events_size());
  EXPECT_TRUE(events.events(events.events_size() - 1).has_carry_finished());
  EXPECT_TRUE(
      MessageDifferencer::Equals(events.events(events.events_size() - 1), expected.events(expected.events_size() - 1)));
}

TEST_F(HttpGatewayTest, StatusesMapToHttpWithAJsonBody) {
  start("s3cret");
  v1::GenerateRequest bad = heavy();
  bad.set_count(0);
  auto r = post("/v1/generate", to_json(bad));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  const auto body = nlohmann::json::parse(r->body);
  EXPECT_EQ(body["code"], 400);
  EXPECT_EQ(body["status"], "INVALID_ARGUMENT");
  EXPECT_THAT(body["message"].get<std::string>(), HasSubstr("count"));
  r = post("/v1/models:reload", "");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_THAT(r->body, HasSubstr("\"status\":\"UNAUTHENTICATED\""));
  r = post("/v1/models:reload", "", "application/json", {{"Authorization", "Bearer wrong"}});
  EXPECT_EQ(r->status, 401);
  r = post("/v1/models:reload", "", "application/json", {{"Authorization", "Bearer s3cret"}});
  EXPECT_EQ(r->status, 200);
  r = client_->Put("/v1/models/classifier-colour/versions", "{}", "application/json");
  EXPECT_EQ(r->status, 401);
  r = client_->Put("/v1/models/classifier-colour/versions", {{"Authorization", "Bearer s3cret"}}, "{}",
                   "application/json");
  EXPECT_EQ(r->status, 404);
  EXPECT_THAT(r->body, HasSubstr("NOT_FOUND"));
  // A client's malformed body.
  r = post("/v1/generate", to_json(heavy()), "text/plain");
  EXPECT_EQ(r->status, 415);
  r = post("/v1/generate", "{\"count\": " + std::string(1 << 20, '[') + "}");
  EXPECT_EQ(r->status, 400);
  EXPECT_THAT(r->body, HasSubstr("not a GenerateRequest in JSON"));
  r = post("/v1/generate", R"({"cuont": 1})");
  EXPECT_EQ(r->status, 400);
  r = client_->Get("/v1/train");
  EXPECT_EQ(r->status, 404);
  r = client_->Get("/v1/generate");
  EXPECT_EQ(r->status, 405);
  // Counted by route and status.
  const std::string metrics = server_->metrics().serialize();
  EXPECT_THAT(metrics, HasSubstr("motion_http_requests_total{code=\"400\",method=\"POST\",route=\"/v1/generate\"}"));
  EXPECT_THAT(metrics,
              HasSubstr("motion_http_requests_total{code=\"401\",method=\"POST\",route=\"/v1/models:reload\"}"));
}

TEST_F(HttpGatewayTest, HealthIsReadyOnlyWhenModelsServe) {
  fs::remove_all(root_);
  start();
  auto r = client_->Get("/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(r->body, R"({"status":"NOT_SERVING"})");
  publish_model_version((root_ / "classifier-balance").string(),
                        testing_support::fitted_classifier(Task::kBalance, 3).to_checkpoint());
  EXPECT_EQ(post("/v1/models:reload", "")->status, 200);
  r = client_->Get("/v1/health");
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, R"({"status":"SERVING"})");
}

// Every path and method of the document, with an empty body: the answer is one it documents, as JSON.
TEST_F(HttpGatewayTest, EveryDocumentedPathAnswersAsDocumented) {
  start();
  const auto r = client_->Get("/v1/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const auto doc = nlohmann::json::parse(r->body);
  EXPECT_EQ(doc["openapi"], "3.0.3");
  EXPECT_TRUE(doc["components"]["schemas"].contains("GenerateRequest"));
  EXPECT_EQ(doc["components"]["schemas"]["GenerateRequest"]["properties"]["seed"]["type"], "string");  // uint64
  int operations = 0;
  for (const auto& [path, methods] : doc["paths"].items()) {
    std::string concrete = path;
    if (const auto at = concrete.find("{name}"); at != std::string::npos) concrete.replace(at, 6, "classifier-balance");
    for (const auto& [method, op] : methods.items()) {
      httplib::Result answer = method == "get"    ? client_->Get(concrete.c_str())
                               : method == "post" ? post(concrete, "{}")
                                                  : client_->Put(concrete.c_str(), "{}", "application/json");
      ASSERT_TRUE(answer) << method << " " << path;
      EXPECT_TRUE(op["responses"].contains(std::to_string(answer->status)))
          << method << " " << path << " answered " << answer->status << ": " << answer->body.substr(0, 200);
      EXPECT_TRUE(nlohmann::json::accept(answer->body)) << method << " " << path;
      ++operations;
    }
  }
  EXPECT_EQ(operations, 8);
}

}  // namespace
}  // namespace motion::server
