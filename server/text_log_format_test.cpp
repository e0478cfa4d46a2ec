#include "server/text_log_format.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

namespace motion::server {
namespace {

// A label value with a newline wrote a second, forged line into the text log.
TEST(TextLogFormatTest, AMessageWithNewlinesIsOneLine) {
  std::ostringstream stream;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(stream);
  spdlog::logger logger("motiond", sink);
  logger.set_formatter(make_text_log_formatter());
  logger.warn("error='labels[weight]: unknown value 'x\n2026-12-18T00:00:00.000 info rpc id=9 status=OK''");
  const std::string text = stream.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find("warning error='labels[weight]: unknown value 'x\\n2026-12-18"), std::string::npos) << text;
}

}  // namespace
}  // namespace motion::server
