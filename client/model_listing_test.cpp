#include "client/model_listing.h"

#include <gtest/gtest.h>

namespace motion::client {
namespace {

motion::v1::ModelInfo model_with_versions() {
  motion::v1::ModelInfo m;
  m.set_name("classifier-weight");
  m.set_kind("classifier");
  m.set_version(5);
  m.set_task("weight");
  m.set_state(motion::v1::MODEL_STATE_AVAILABLE);
  m.set_policy("latest");
  for (int64_t v : {1, 2, 3, 4, 5}) m.add_versions(v);
  m.add_serving_versions(5);
  m.add_unserved_versions(4);                 // refused by the gate
  (*m.mutable_failed_versions())[3] = "bad";  // does not load
  (*m.mutable_version_labels())["stable"] = 5;
  (*m.mutable_version_labels())["canary"] = 2;
  return m;
}

TEST(ModelListing, RollbackSkipsVersionsThatFailOrAreUnserved) {
  const motion::v1::ModelInfo m = model_with_versions();
  EXPECT_EQ(previous_version(m, 5), 2);
  EXPECT_EQ(previous_version(m, 2), 1);
  EXPECT_EQ(previous_version(m, 1), 0);
}

TEST(ModelListing, LineShowsPolicyServingAndSortedLabels) {
  const std::string line = model_line(model_with_versions());
  EXPECT_NE(line.find("classifier-weight"), std::string::npos);
  EXPECT_NE(line.find("v5"), std::string::npos);
  EXPECT_NE(line.find("available policy latest serving [5] canary=2,stable=5"), std::string::npos) << line;
  motion::v1::ModelInfo failed = model_with_versions();
  failed.set_state(motion::v1::MODEL_STATE_FAILED);
  failed.set_error("no weights");
  const std::string failed_line = model_line(failed);
  EXPECT_NE(failed_line.find("failed policy"), std::string::npos);
  EXPECT_EQ(failed_line.substr(failed_line.size() - 12), ": no weights");
}

TEST(ModelListing, JsonHasEveryVersionField) {
  const nlohmann::json j = model_json(model_with_versions());
  EXPECT_EQ(j["versions"].size(), 5u);
  EXPECT_EQ(j["unserved_versions"], nlohmann::json::array({4}));
  EXPECT_EQ(j["failed_versions"]["3"], "bad");
  EXPECT_EQ(j["version_labels"]["canary"], 2);
  EXPECT_EQ(j["serving_versions"], nlohmann::json::array({5}));
}

TEST(ModelListing, JsonHasEachServingGeneratorVersionsLabelsAndSceneRanges) {
  motion::v1::ModelInfo m;
  m.set_kind("generator");
  m.set_default_generator(true);
  motion::v1::LabelSchema* weight = m.add_labels();
  weight->set_name("weight");
  weight->add_values("heavy");
  motion::v1::GeneratorVersionSchema* plain = m.add_version_schemas();
  plain->set_version(10);
  *plain->add_labels() = *weight;
  motion::v1::GeneratorVersionSchema* scene = m.add_version_schemas();
  scene->set_version(16);
  motion::v1::SceneInputRange* height = scene->add_scene_inputs();
  height->set_name("start_table_height_m");
  height->set_min(0.556);
  height->set_max(1.045);
  height->set_default_value(0.75);
  const nlohmann::json j = model_json(m);
  EXPECT_EQ(j["labels"]["weight"], nlohmann::json::array({"heavy"}));
  EXPECT_FALSE(j.contains("scene_inputs"));
  EXPECT_EQ(j["default_generator"], true);
  EXPECT_EQ(j["version_schemas"]["10"]["labels"]["weight"], nlohmann::json::array({"heavy"}));
  EXPECT_FALSE(j["version_schemas"]["10"].contains("scene_inputs"));
  EXPECT_EQ(j["version_schemas"]["16"]["scene_inputs"]["start_table_height_m"],
            nlohmann::json::array({0.556, 1.045, 0.75}));
  EXPECT_FALSE(j["version_schemas"]["16"].contains("labels"));
}

}  // namespace
}  // namespace motion::client
