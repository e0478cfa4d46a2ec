#include "server/json_log_format.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <sstream>

namespace motion::server {
namespace {

TEST(JsonLogFormatTest, EscapesQuotesBackslashesAndControlCharacters) {
  std::string out;
  append_json_escaped(
      "a\"b\\c\nd\te\x01\x7f"
      "\xc3\xa9",
      out);
  EXPECT_EQ(out, "a\\\"b\\\\c\\nd\\te\\u0001\\u007f\xc3\xa9");
}

TEST(JsonLogFormatTest, EveryLineIsOneParsableObject) {
  std::ostringstream stream;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(stream);
  spdlog::logger logger("motiond", sink);
  logger.set_formatter(make_json_log_formatter());
  const std::string nasty = "rpc error='sequences[0].marker_names[3]: marker \"L\\FHD\" listed twice'\n\tnext";
  logger.info("{}", nasty);
  logger.warn("plain");
  std::istringstream lines(stream.str());
  std::string line;
  std::getline(lines, line);
  const nlohmann::json first = nlohmann::json::parse(line);
  EXPECT_EQ(first.at("msg"), nasty);
  EXPECT_EQ(first.at("level"), "info");
  EXPECT_EQ(first.at("logger"), "motiond");
  EXPECT_EQ(first.at("time").get<std::string>().back(), 'Z');
  std::getline(lines, line);
  EXPECT_EQ(nlohmann::json::parse(line).at("level"), "warning");
}

}  // namespace
}  // namespace motion::server
