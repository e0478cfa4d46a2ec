#include "client/connection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace motion::client
