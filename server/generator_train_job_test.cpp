// Train's target "generator": the hyperparameters checked (defaults, every limit named), the model name,
// the resume job, and the job checkpoint's place.
#include "server/generator_train_job.h"

#include <gmock/gmock.h>
#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/generate/gan_hyperparameters.h"
#include "server/request_error.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void expect_refused(const std::function<void(v1::GeneratorHyperparameters&)>& change, const std::string& text,
                    grpc::StatusCode code = grpc::StatusCode::INVALID_ARGUMENT) {
  v1::GeneratorHyperparameters h;
  change(h);
  try {
    plan_generator_training(h, "/nonexistent");
    ADD_FAILURE() << "accepted; expected: " << text;
  } catch (const RequestError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(GeneratorTrainPlanTest, DefaultsAreMotionLabsTrainGenerator) {
  const GeneratorTrainPlan plan = plan_generator_training({}, "");
  const GeneratorRunOptions& r = plan.run;
  EXPECT_EQ(plan.model_name, "generator-cond");
  EXPECT_EQ(r.variant, GanVariant::kWganGp);
  EXPECT_EQ(r.condition, (std::vector<std::string>{"weight", "balance"}));
  EXPECT_EQ(r.output, GeneratorOutput::kMarkers);
  EXPECT_EQ(r.augment_factor, 27);
  EXPECT_FALSE(r.scale_about_floor);
  EXPECT_DOUBLE_EQ(r.scale_spread, 0.15);
  EXPECT_EQ(r.held_out_participants, 3);
  EXPECT_EQ(r.seed, 1u);
  EXPECT_FALSE(r.truncation);
  EXPECT_EQ(r.training.epochs, 200);
  EXPECT_EQ(r.training.batch_size, 64);
  EXPECT_EQ(r.training.n_critic, 15);
  EXPECT_DOUBLE_EQ(r.training.learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(r.training.gp_lambda, 10);
  EXPECT_TRUE(plan.resume_path.empty());

  v1::GeneratorHyperparameters h;
  h.set_unconditional(true);
  h.set_gp_lambda(0);
  h.set_held_out_participants(0);
  h.set_output("rigid-grounded");
  h.set_truncation(0.8);
  h.set_scale_centre("floor");
  h.set_scale_spread(0);
  const GeneratorTrainPlan u = plan_generator_training(h, "");
  EXPECT_TRUE(u.run.scale_about_floor);
  EXPECT_DOUBLE_EQ(u.run.scale_spread, 0);
  EXPECT_EQ(u.model_name, "generator");
  EXPECT_TRUE(u.run.condition.empty());
  EXPECT_DOUBLE_EQ(u.run.training.gp_lambda, 0);
  EXPECT_EQ(u.run.held_out_participants, 0);
  EXPECT_EQ(u.run.output, GeneratorOutput::kRigidGrounded);
  EXPECT_DOUBLE_EQ(*u.run.truncation, 0.8);
}

TEST(GeneratorTrainPlanTest, EveryLimitIsNamed) {
  using H = v1::GeneratorHyperparameters;
  expect_refused([](H& h) { h.set_epochs(100001); }, "generator.epochs: must be in [1, 100000]");
  expect_refused([](H& h) { h.set_batch_size(5000); }, "generator.batch_size");
  expect_refused([](H& h) { h.set_n_critic(1001); }, "generator.n_critic");
  expect_refused([](H& h) { h.set_learning_rate(2); }, "generator.learning_rate: must be in (0, 1]");
  expect_refused([](H& h) { h.set_gp_lambda(-1); }, "generator.gp_lambda");
  expect_refused([](H& h) { h.set_augmentation_factor(65); }, "generator.augmentation_factor: must be in [1, 64]");
  expect_refused([](H& h) { h.set_held_out_participants(13); }, "generator.held_out_participants");
  expect_refused([](H& h) { h.set_variant("gan"); }, "generator.variant: unknown generator variant 'gan'");
  expect_refused([](H& h) { h.set_output("bones"); }, "generator.output");
  expect_refused([](H& h) { h.set_scale_centre("hips"); }, "generator.scale_centre: must be trunk or floor");
  expect_refused([](H& h) { h.set_scale_spread(0.6); }, "generator.scale_spread: must be in [0, 0.5] (got 0.6)");
  expect_refused([](H& h) { h.set_scale_spread(-0.01); }, "generator.scale_spread: must be in [0, 0.5]");
  expect_refused([](H& h) { h.set_scale_spread(std::nan("")); }, "generator.scale_spread: must be in [0, 0.5]");
  expect_refused([](H& h) { h.set_roughness_weight(1001); }, "generator.roughness_weight: must be in [0, 1000]");
  expect_refused([](H& h) { h.set_scene_weight(-1); }, "generator.scene_weight: must be in [0, 1000000]");
  expect_refused([](H& h) { h.add_condition("colour"); }, "generator.condition");
  expect_refused(
      [](H& h) {
        h.set_unconditional(true);
        h.add_condition("weight");
      },
      "generator.condition: must be empty");
  expect_refused(
      [](H& h) {
        h.set_unconditional(true);
        h.set_aux_classifier_weight(1);
      },
      "need a condition");
  expect_refused([](H& h) { h.set_mismatch_weight(1); }, "generator.mismatch_weight");
  expect_refused([](H& h) { h.set_foot_contact_weight(std::nan("")); }, "generator.foot_contact_weight");
  expect_refused([](H& h) { h.set_truncation(0.05); }, "generator.truncation: must be 0 (no truncation)");
  expect_refused([](H& h) { h.set_model("../classifier-balance"); }, "generator.model");
  expect_refused([](H& h) { h.set_model(".training"); }, "generator.model");
  expect_refused([](H& h) { h.set_resume_job("../x"); }, "generator.resume_job");
  expect_refused([](H& h) { h.set_resume_job("train-1"); }, "no training checkpoint of job 'train-1'",
                 grpc::StatusCode::NOT_FOUND);
}

// Every numeric field reaches the run as its table entry says: the losses of
// the shipped scene recipe included.
TEST(GeneratorTrainPlanTest, SceneRecipeFieldsReachTheRun) {
  v1::GeneratorHyperparameters h;
  h.set_scene_inputs(true);
  h.set_scene_weight(2);
  h.set_clearance_weight(0.5);
  h.set_roughness_weight(3);
  h.set_max_critic_steps(7);
  const GeneratorTrainPlan plan = plan_generator_training(h, "");
  EXPECT_TRUE(plan.run.scene_inputs);
  EXPECT_DOUBLE_EQ(plan.run.training.scene_weight, 2);
  EXPECT_DOUBLE_EQ(plan.run.training.clearance_weight, 0.5);
  EXPECT_DOUBLE_EQ(plan.run.training.roughness_weight, 3);
  EXPECT_EQ(plan.run.training.max_critic_steps, 7);
}

// Every table entry marked as a request field is a numeric field of
// GeneratorHyperparameters under its name (the Train job and motionctl read
// and set them by that name).
TEST(GeneratorTrainPlanTest, EveryRequestHyperparameterIsANumericField) {
  const google::protobuf::Descriptor* message = v1::GeneratorHyperparameters::descriptor();
  for (const GanHyperparameter& entry : kGanHyperparameters) {
    if (!entry.in_proto) continue;
    const google::protobuf::FieldDescriptor* field = message->FindFieldByName(std::string(entry.name));
    ASSERT_NE(field, nullptr) << entry.name;
    const auto type = field->cpp_type();
    EXPECT_TRUE(type == google::protobuf::FieldDescriptor::CPPTYPE_UINT32 ||
                type == google::protobuf::FieldDescriptor::CPPTYPE_UINT64 ||
                type == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE)
        << entry.name;
  }
}

TEST(GeneratorTrainPlanTest, AResumeJobIsItsCheckpointInTheModelFolder) {
  const fs::path root = fs::temp_directory_path() / ("motion_gen_plan_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string path = generator_job_checkpoint(root.string(), "generator-cond", "train-7");
  EXPECT_EQ(path, (root / "generator-cond" / ".training" / "train-7.ckpt").string());
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << "x";
  v1::GeneratorHyperparameters h;
  h.set_resume_job("train-7");
  EXPECT_EQ(plan_generator_training(h, root.string()).resume_path, path);
  fs::remove_all(root);
}

}  // namespace
}  // namespace motion::server
