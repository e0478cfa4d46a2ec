#include "core/generate/gan_hyperparameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace motion {
namespace {

using ::testing::HasSubstr;

TEST(GanHyperparametersTest, NamesAndFlagsAreUniqueAndDefaultsInRange) {
  std::set<std::string_view> names, flags;
  for (const GanHyperparameter& h : kGanHyperparameters) {
    EXPECT_TRUE(names.insert(h.name).second) << h.name;
    EXPECT_TRUE(flags.insert(h.flag).second) << h.flag;
    EXPECT_NO_THROW(check_gan_hyperparameter(h, h.default_value)) << h.name;
    EXPECT_FALSE(h.help.empty()) << h.name;
  }
  static_assert(gan_default("n_critic") == 15);
  static_assert(gan_defaults()[0] == kGanHyperparameters[0].default_value);
}

TEST(GanHyperparametersTest, RangesAreCheckedAndNamedInTheMessage) {
  const GanHyperparameter& epochs = gan_hyperparameter("epochs");
  EXPECT_EQ(gan_range_text(epochs), "[1, 100000]");
  EXPECT_EQ(gan_range_text(gan_hyperparameter("learning_rate")), "(0, 1]");
  try {
    check_gan_hyperparameter(epochs, 100001);
    ADD_FAILURE() << "accepted 100001 epochs";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "must be in [1, 100000] (got 100001)");
  }
  EXPECT_THROW(check_gan_hyperparameter(epochs, 2.5), std::invalid_argument);
  EXPECT_THROW(check_gan_hyperparameter(epochs, std::nan("")), std::invalid_argument);
  EXPECT_THROW(check_gan_hyperparameter(gan_hyperparameter("learning_rate"), 0), std::invalid_argument);
  EXPECT_NO_THROW(check_gan_hyperparameter(gan_hyperparameter("learning_rate"), 1));
  EXPECT_THROW(gan_hyperparameter("colour"), std::invalid_argument);
}

TEST(GanHyperparametersTest, CommandLineTextIsParsedWhole) {
  const GanHyperparameter& lambda = gan_hyperparameter("gp_lambda");
  EXPECT_EQ(gan_hyperparameter_text_problem(lambda, "10"), "");
  EXPECT_EQ(gan_hyperparameter_text_problem(lambda, "0.5"), "");
  EXPECT_THAT(gan_hyperparameter_text_problem(lambda, "ten"), HasSubstr("not a number: 'ten'"));
  EXPECT_THAT(gan_hyperparameter_text_problem(lambda, "10x"), HasSubstr("not a number"));
  EXPECT_THAT(gan_hyperparameter_text_problem(lambda, ""), HasSubstr("not a number"));
  EXPECT_EQ(gan_hyperparameter_text_problem(lambda, "1001"), "must be in [0, 1000] (got 1001)");
  EXPECT_EQ(gan_number_text(1e-4), "1e-04");
  EXPECT_EQ(gan_number_text(200), "200");
}

}  // namespace
}  // namespace motion
