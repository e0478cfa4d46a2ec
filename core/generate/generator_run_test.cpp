// A generator run's set-up: the scale centre's names, the scale spread's
// limits, and the spread reaching the augmentation and the provenance.
#include "core/generate/generator_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

const SynthesisCorpus& tiny_corpus() {
  static const SynthesisCorpus corpus = prepare_synthesis_corpus(testing_support::labelled_synthetic_carries());
  return corpus;
}

GeneratorRunOptions tiny_run(double scale_spread) {
  GeneratorRunOptions o;
  o.augment_factor = 3;
  o.held_out_participants = 0;
  o.scale_about_floor = true;
  o.scale_spread = scale_spread;
  return o;
}

TEST(GeneratorRunTest, ScaleCentreNamesRoundTrip) {
  EXPECT_FALSE(parse_scale_centre("trunk"));
  EXPECT_TRUE(parse_scale_centre("floor"));
  EXPECT_STREQ(scale_centre_name(parse_scale_centre("floor")), "floor");
  EXPECT_STREQ(scale_centre_name(parse_scale_centre("trunk")), "trunk");
  EXPECT_THROW(parse_scale_centre("hips"), std::invalid_argument);
}

TEST(GeneratorRunTest, ScaleSpreadIsWithinZeroAndItsMaximum) {
  const GanHyperparameter& spread = gan_hyperparameter("scale_spread");
  GeneratorRunOptions options;
  EXPECT_NO_THROW(set_gan_hyperparameter(options, spread, 0));
  EXPECT_NO_THROW(set_gan_hyperparameter(options, spread, spread.max));
  for (double bad : {-0.01, spread.max + 0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      set_gan_hyperparameter(options, spread, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("must be in [0, 0.5]"));
    }
  }
  try {
    (void)set_up_generator_run(tiny_corpus(), tiny_run(0.7), "tiny");
    ADD_FAILURE() << "a spread of 0.7 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("scale_spread: must be in [0, 0.5] (got 0.7)"));
  }
}

// Every hyperparameter of the table has its home in the options, whose
// defaults are the table's, and a value set is the value read back.
TEST(GeneratorRunTest, EveryHyperparameterIsAnOptionWithTheTablesDefault) {
  GeneratorRunOptions options;
  for (const GanHyperparameter& h : kGanHyperparameters) {
    EXPECT_EQ(gan_hyperparameter_value(options, h), h.default_value) << h.name;
    const double inside = h.integer ? std::floor((h.min + h.max) / 2) : (h.min + h.max) / 2;
    set_gan_hyperparameter(options, h, inside);
    EXPECT_EQ(gan_hyperparameter_value(options, h), inside) << h.name;
  }
  EXPECT_THROW(set_gan_hyperparameter(options, gan_hyperparameter("n_critic"), 2.5), std::invalid_argument);
  EXPECT_THROW(set_gan_hyperparameter(options, gan_hyperparameter("learning_rate"), 0), std::invalid_argument);
}

TEST(GeneratorRunTest, ScaleSpreadReachesTheAugmentationAndTheProvenance) {
  ASSERT_FALSE(tiny_corpus().trials.empty());
  const GeneratorRunSetup none = set_up_generator_run(tiny_corpus(), tiny_run(0), "tiny");
  const GeneratorRunSetup narrow = set_up_generator_run(tiny_corpus(), tiny_run(0.05), "tiny");
  const GeneratorRunSetup again = set_up_generator_run(tiny_corpus(), tiny_run(0.05), "tiny");
  EXPECT_EQ(none.model.provenance.at("scale_spread"), "0");
  EXPECT_EQ(narrow.model.provenance.at("scale_spread"), "0.05");
  EXPECT_EQ(narrow.model.provenance.at("scale_centre"), "floor");
  ASSERT_EQ(none.data.size(), narrow.data.size());
  // The draws are the same (one scale factor per copy whatever the spread), so
  // the sets differ only by the scaling: the same seed and spread repeat it.
  EXPECT_EQ((narrow.data.x.vec() - again.data.x.vec()).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT((none.data.x.vec() - narrow.data.x.vec()).cwiseAbs().maxCoeff(), 1e-3f);
}

TEST(GeneratorRunTest, TheTrainingLogRowHasTheHeadersColumnsInOrder) {
  EXPECT_EQ(generator_training_log_header(),
            "epoch,critic_loss,wasserstein,gradient_penalty,generator_loss,mismatch_gap,aux_loss_real,"
            "aux_accuracy_fake,critic_steps,elapsed_s,foot_contact_loss,scene_end_loss,torso_clearance_loss,"
            "roughness_excess,scene_height_loss,speed_excess,swing_lift_loss,peak_speed_shortfall\n");
  TrainingProgress e;
  e.epoch = 3;
  e.elapsed_s = 9.5;
  e.metrics = {{"critic_loss", 1},        {"wasserstein", 2},   {"gradient_penalty", 3},     {"generator_loss", 4},
               {"mismatch_gap", 5},       {"aux_loss_real", 6}, {"aux_accuracy_fake", 7},    {"critic_steps", 8},
               {"foot_contact_loss", 10}, {"speed_excess", 11}, {"peak_speed_shortfall", 12}};
  // A motion term the run did not have is 0.
  EXPECT_EQ(generator_training_log_row(e), "3,1,2,3,4,5,6,7,8,9.5,10,0,0,0,0,11,0,12\n");
  e.metrics.erase("critic_steps");
  EXPECT_THROW(generator_training_log_row(e), std::out_of_range);
}

}  // namespace
}  // namespace motion
