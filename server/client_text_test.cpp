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
  // Whatever a message still holds, it leaves as one line.
  EXPECT_EQ(bounded_status_message("model 'a\nb\x01'"), "model 'a\\x0ab\\x01'");
}

TEST(ClientTextTest, NumbersReadBackAsTheValueThatWasRefused) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(0.09999999999), "0.09999999999");
  EXPECT_EQ(number_text(0.9500000001), "0.9500000001");
  EXPECT_EQ(number_text(1e-300), "1e-300");
  EXPECT_EQ(number_text(100000), "100000");
  EXPECT_EQ(number_text(-5), "-5");
  EXPECT_EQ(number_text(1.8e20), "1.8e+20");
  EXPECT_EQ(std::stod(number_text(1.0 / 3.0)), 1.0 / 3.0);
}

}  // namespace
}  // namespace motion::server
