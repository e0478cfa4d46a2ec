#include "server/client_text.h"

#include <gtest/gtest.h>

namespace motion::server {
namespace {

TEST(ClientTextTest, CutsLongTextAtACharacterBoundaryAndSaysHowLongItWas) {
  EXPECT_EQ(client_text("heavy"), "heavy");
  const std::string long_name(1'000'000, 'x');
  const std::string shown = client_text(long_name);
  EXPECT_EQ(shown, std::string(kMaxEchoedBytes, 'x') + "... (1000000 bytes)");
  // "é" is two bytes: a cut never leaves half of it.
  std::string accents;
  for (int i = 0; i < 40; ++i) accents += "\xc3\xa9";
  EXPECT_EQ(client_text(accents, 5), "\xc3\xa9\xc3\xa9... (80 bytes)");
}

TEST(ClientTextTest, EscapesControlCharactersSoALineStaysOneLine) {
  EXPECT_EQ(client_text("a\nb\r\tc\x01\x7f\\d"), "a\\nb\\r\\tc\\x01\\x7f\\\\d");
  std::string out;
  append_control_escaped("line\n2026-01-01 info forged", out);
  EXPECT_EQ(out.find('\n'), std::string::npos);
}

TEST(ClientTextTest, StatusMessagesAreBounded) {
  EXPECT_EQ(bounded_status_message("short"), "short");
  const std::string cut = bounded_status_message(std::string(5000, 'm'));
  EXPECT_LE(cut.size(), kMaxStatusBytes + 32);
  EXPECT_NE(cut.find("(5000 bytes)"), std::string::npos);
}

}  // namespace
}  // namespace motion::server
