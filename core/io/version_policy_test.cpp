// Version policies and versions.json: parsing, round trip, malformed files
// naming the key, and which versions a policy may serve.
#include "core/io/version_policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace motion {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string parse_error(const std::string& text) {
  try {
    parse_version_config(text, "versions.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string policy_error(const std::string& text) {
  try {
    VersionPolicy::parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VersionPolicy, ParsesLatestLatestNAndSpecific) {
  EXPECT_EQ(VersionPolicy::parse("latest").latest, 1);
  EXPECT_EQ(VersionPolicy::parse("latest:3").latest, 3);
  const VersionPolicy s = VersionPolicy::parse("specific:4,2,4");
  EXPECT_EQ(s.kind, VersionPolicy::Kind::kSpecific);
  EXPECT_EQ(s.versions, (std::vector<int64_t>{2, 4}));
  for (const char* text : {"latest", "latest:3", "specific:2,4"})
    EXPECT_EQ(VersionPolicy::parse(text).to_string(), text);
}

TEST(VersionPolicy, RejectsMalformedPoliciesNamingThem) {
  EXPECT_THAT(policy_error("newest"), HasSubstr("unknown policy 'newest'"));
  EXPECT_THAT(policy_error("latest:0"), HasSubstr("latest:N"));
  EXPECT_THAT(policy_error("latest:x"), HasSubstr("not a positive whole number"));
  EXPECT_THAT(policy_error("latest:101"), HasSubstr("exceeds 100"));
  EXPECT_THAT(policy_error("specific:"), HasSubstr("names no version"));
  EXPECT_THAT(policy_error("specific:2,-1"), HasSubstr("'-1'"));
}

TEST(VersionConfig, RoundTripsThroughJson) {
  VersionConfig c;
  c.policy = VersionPolicy::parse("specific:2,4");
  c.labels = {{"stable", 2}, {"canary", 4}};
  c.unserved = {5};
  EXPECT_EQ(parse_version_config(version_config_json(c), "x"), c);
  EXPECT_EQ(parse_version_config(version_config_json({}), "x"), VersionConfig{});
}

TEST(VersionConfig, MalformedFilesNameTheKey) {
  EXPECT_THAT(parse_error("{"), HasSubstr("versions.json: not JSON"));
  EXPECT_THAT(parse_error("[]"), HasSubstr("must be a JSON object"));
  EXPECT_THAT(parse_error(R"({"policy": 3})"), HasSubstr("policy: must be a string"));
  EXPECT_THAT(parse_error(R"({"policy": "oldest"})"), HasSubstr("unknown policy"));
  EXPECT_THAT(parse_error(R"({"labels": {"stable": 0}})"), HasSubstr("labels.stable"));
  EXPECT_THAT(parse_error(R"({"labels": {"st able": 1}})"), HasSubstr("'st able'"));
  EXPECT_THAT(parse_error(R"({"labels": {"stable": "2"}})"), HasSubstr("not a version number"));
  EXPECT_THAT(parse_error(R"({"unserved": [1, "x"]})"), HasSubstr("unserved"));
  EXPECT_THAT(parse_error(R"({"colour": 1})"), HasSubstr("colour: unknown key"));
}

TEST(VersionConfig, BatchingSettingsRoundTripAndAreBounded) {
  VersionConfig c;
  c.batching.max_batch = 32;
  c.batching.max_delay_us = 500;
  EXPECT_EQ(parse_version_config(version_config_json(c), "x"), c);
  const VersionConfig only_batch = parse_version_config(R"({"batching": {"max_batch": 8}})", "x");
  EXPECT_EQ(only_batch.batching.max_batch, 8);
  EXPECT_FALSE(only_batch.batching.max_delay_us.has_value());
  EXPECT_THAT(parse_error(R"({"batching": 8})"), HasSubstr("batching: must be an object"));
  EXPECT_THAT(parse_error(R"({"batching": {"max_batch": 0}})"),
              HasSubstr("batching.max_batch: 0 is not an integer in 1..1024"));
  EXPECT_THAT(parse_error(R"({"batching": {"max_batch": 1025}})"), HasSubstr("1..1024"));
  EXPECT_THAT(parse_error(R"({"batching": {"max_delay_us": -1}})"),
              HasSubstr("max_delay_us: -1 is not an integer in 0..100000"));
  EXPECT_THAT(parse_error(R"({"batching": {"max_delay": 5}})"), HasSubstr("batching.max_delay: unknown key"));
}

TEST(VersionConfig, LabelNamesAreBounded) {
  EXPECT_NO_THROW(check_label_name("canary-2.b_c"));
  EXPECT_THROW(check_label_name(""), std::invalid_argument);
  EXPECT_THROW(check_label_name(std::string(65, 'a')), std::invalid_argument);
  EXPECT_THROW(check_label_name("a\nb"), std::invalid_argument);
  VersionConfig many;
  for (std::size_t i = 0; i <= kMaxLabels; ++i) many.labels["l" + std::to_string(i)] = 1;
  EXPECT_THROW(check_config_size(many), std::invalid_argument);
  EXPECT_THAT(parse_error(version_config_json(many)), HasSubstr("labels exceed the limit of 64"));
}

TEST(VersionConfig, ReadsAndWritesTheFileBesideTheVersions) {
  const fs::path dir = fs::temp_directory_path() / ("motion_version_config_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(read_version_config(dir.string()), VersionConfig{});  // no file: the defaults
  VersionConfig c;
  c.labels["stable"] = 1;
  write_version_config(dir.string(), c);
  EXPECT_TRUE(fs::exists(dir / kVersionConfigFileName));
  EXPECT_EQ(read_version_config(dir.string()), c);
  std::ofstream(dir / kVersionConfigFileName) << "{\"policy\": \"x\"}";
  EXPECT_THROW(read_version_config(dir.string()), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(VersionPolicy, CandidatesAreNewestFirstWithinThePolicy) {
  const std::vector<int64_t> disk = {1, 2, 3, 5};
  VersionConfig config;
  EXPECT_EQ(policy_candidates(VersionPolicy::parse("latest"), config, disk), (std::vector<int64_t>{5, 3, 2, 1}));
  config.unserved = {5};
  EXPECT_EQ(policy_candidates(VersionPolicy::parse("latest:2"), config, disk), (std::vector<int64_t>{3, 2, 1}));
  EXPECT_EQ(policy_wanted(VersionPolicy::parse("latest:2")), 2u);
  // A specific policy serves what it lists, unserved or not, when it is on disk.
  EXPECT_EQ(policy_candidates(VersionPolicy::parse("specific:1,5,9"), config, disk), (std::vector<int64_t>{5, 1}));
  EXPECT_EQ(policy_wanted(VersionPolicy::parse("specific:1,5,9")), 3u);
}

}  // namespace
}  // namespace motion
