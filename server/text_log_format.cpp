#include "server/text_log_format.h"

#include <spdlog/pattern_formatter.h>

#include <string>
#include <string_view>

#include "server/client_text.h"

namespace motion::server {
namespace {

// The %* flag: the log message with control characters escaped.
class ControlEscapedMessageFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    std::string escaped;
    escaped.reserve(msg.payload.size() + 16);
    append_control_escaped(std::string_view(msg.payload.data(), msg.payload.size()), escaped);
    dest.append(escaped.data(), escaped.data() + escaped.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<ControlEscapedMessageFlag>();
  }
};

}  // namespace

std::unique_ptr<spdlog::formatter> make_text_log_formatter() {
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<ControlEscapedMessageFlag>('*').set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %*");
  return formatter;
}

}  // namespace motion::server
