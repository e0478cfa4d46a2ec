// to_canonical_json: protobuf's own JSON reader gives back an equal message
// for every kind of field the service's messages hold, and the text follows
// the canonical mapping where it is fixed (names, 64-bit strings, enums,
// defaults left out, base64 bytes, special floats).
#include "server/proto_json.h"

#include <gmock/gmock.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motion/v1/motion.pb.h"

namespace motion::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

template <class Message>
Message read_back(const std::string& json) {
  Message m;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &m);
  EXPECT_TRUE(status.ok()) << status.message() << "\n" << json;
  return m;
}

TEST(ProtoJsonTest, ProtobufReadsBackAnEqualMessage) {
  v1::GenerateResponse g;
  v1::Sequence* s = g.add_sequences();
  s->set_frame_rate_hz(11.731);
  s->set_frames(2);
  s->add_marker_names("LFHD");
  s->add_marker_names("quote \" backslash \\ newline \n tab \t bell \x07 é");
  for (float v : {0.1f, -1.25e-7f, 3.4e38f, 1.0f / 3.0f, 0.0f, -0.0f}) s->add_positions(v);
  g.add_durations_s(2.6666666666666665);
  g.set_model_name("generator-cond");
  g.set_model_version(10);
  const std::string json = to_canonical_json(g);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(read_back<v1::GenerateResponse>(json), g)) << json;
  EXPECT_THAT(json, HasSubstr("\"frameRateHz\":11.731"));
  EXPECT_THAT(json, HasSubstr("\"modelVersion\":\"10\""));  // int64 as a string
  EXPECT_THAT(json, Not(HasSubstr("\"id\"")));              // defaults left out

  v1::ListModelsResponse models;
  v1::ModelInfo* m = models.add_models();
  m->set_name("classifier-balance");
  m->set_state(v1::MODEL_STATE_AVAILABLE);
  m->add_versions(1);
  m->add_versions(2);
  (*m->mutable_version_labels())["stable"] = 1;
  (*m->mutable_failed_versions())[3] = "version 3 failed to load";
  (*m->mutable_metrics())["validation_accuracy"] = 0.8125;
  (*m->mutable_provenance())["corpus"] = "simulated";
  const std::string listed = to_canonical_json(models);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(read_back<v1::ListModelsResponse>(listed), models))
      << listed;
  EXPECT_THAT(listed, HasSubstr("\"state\":\"MODEL_STATE_AVAILABLE\""));
  EXPECT_THAT(listed, HasSubstr("\"failedVersions\":{\"3\":\"version 3 failed to load\"}"));
}

TEST(ProtoJsonTest, BytesAreBase64) {
  for (const std::string& bytes :
       {std::string(""), std::string("g"), std::string("gl"), std::string("glT"), std::string("glTF\x02\0\xff", 7)}) {
    v1::Animation a;
    a.set_glb(bytes);
    const std::string text = to_canonical_json(a);
    EXPECT_EQ(read_back<v1::Animation>(text).glb(), bytes) << text;
  }
  v1::Animation a;
  a.set_glb("glTF");
  EXPECT_EQ(to_canonical_json(a), R"({"glb":"Z2xURg=="})");
}

TEST(ProtoJsonTest, SpecialFloatsAndOptionalFields) {
  v1::GenerateRequest r;
  r.set_truncation(0.0);  // proto3 optional: printed although 0
  r.set_seed(std::numeric_limits<uint64_t>::max());
  const std::string json = to_canonical_json(r);
  EXPECT_THAT(json, HasSubstr("\"truncation\":0"));
  EXPECT_THAT(json, HasSubstr("\"seed\":\"18446744073709551615\""));
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(read_back<v1::GenerateRequest>(json), r));

  v1::Sequence s;
  s.add_positions(std::numeric_limits<float>::quiet_NaN());
  s.add_positions(std::numeric_limits<float>::infinity());
  s.add_positions(-std::numeric_limits<float>::infinity());
  EXPECT_THAT(to_canonical_json(s), HasSubstr("[\"NaN\",\"Infinity\",\"-Infinity\"]"));
  const v1::Sequence back = read_back<v1::Sequence>(to_canonical_json(s));
  ASSERT_EQ(back.positions_size(), 3);
  EXPECT_TRUE(std::isnan(back.positions(0)));
  EXPECT_EQ(back.positions(1), std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace motion::server
