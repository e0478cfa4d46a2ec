#include "client/connection.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace motion::client {

const std::string& retry_service_config() {
  static const std::string config = R"({
  "methodConfig": [
    {
      "name": [{"service": "motion.v1.MotionService"}],
      "retryPolicy": {
        "maxAttempts": 5,
        "initialBackoff": "0.05s",
        "maxBackoff": "1s",
        "backoffMultiplier": 2,
        "retryableStatusCodes": ["UNAVAILABLE"]
      }
    },
    {"name": [{"service": "motion.v1.MotionService", "method": "Train"}]}
  ]
})";
  return config;
}

void Connection::add_options(CLI::App& app) {
  app.add_option("--addr", addr_, "server HOST:PORT")->envname("MOTION_ADDR")->capture_default_str();
  deadline_option_ = app.add_option("--deadline", deadline_s_, "seconds per call (train: 24 h unless given)")
                         ->check(CLI::PositiveNumber)
                         ->capture_default_str();
  app.add_option("--token", token_, "bearer token for train and reload")->envname("MOTION_TOKEN");
  app.add_option("--token-file", token_file_, "file holding the bearer token");
  app.add_flag("--tls", tls_, "use TLS (system roots unless --ca)");
  app.add_option("--ca", ca_file_, "PEM root certificates (implies --tls)");
  app.add_flag("--no-retry", no_retry_, "send each call once (no retry of UNAVAILABLE)");
}

std::shared_ptr<grpc::Channel> Connection::channel(int index) const {
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (tls_ || !ca_file_.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!ca_file_.empty()) {
      std::ifstream in(ca_file_);
      if (!in) throw std::runtime_error("cannot read CA file '" + ca_file_ + "'");
      std::ostringstream s;
      s << in.rdbuf();
      ssl.pem_root_certs = s.str();
    }
    creds = grpc::SslCredentials(ssl);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetMaxSendMessageSize(64 << 20);
  if (index >= 0) args.SetInt("motionctl.channel_index", index);
  if (!no_retry_) args.SetServiceConfigJSON(retry_service_config());
  return grpc::CreateCustomChannel(addr_, creds, args);
}

std::string Connection::bearer() const {
  if (!token_.empty()) return token_;
  if (token_file_.empty()) return "";
  std::call_once(token_file_read_, [this] {
    std::ifstream in(token_file_);
    if (!in) throw std::runtime_error("cannot read token file '" + token_file_ + "'");
    std::getline(in, token_from_file_);
    while (!token_from_file_.empty() && (token_from_file_.back() == '\r' || token_from_file_.back() == ' ')) {
      token_from_file_.pop_back();
    }
  });
  return token_from_file_;
}

void Connection::prepare(grpc::ClientContext& ctx, double override_s) const {
  const double s = override_s > 0 ? override_s : deadline_s_;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::microseconds(static_cast<int64_t>(std::max(0.001, s) * 1e6)));
  const std::string b = bearer();
  if (!b.empty()) ctx.AddMetadata("authorization", "Bearer " + b);
}

bool Connection::deadline_given() const { return deadline_option_ != nullptr && deadline_option_->count() > 0; }

}  // namespace motion::client
