// The generator pipeline: condition schema, the GeneratorModel bundle
// (checkpoint round trip, deterministic generation, real-time resampling),
// the generator's trainer (its motion terms and option checks), and the evaluation's
// own metrics (nearest-neighbour distances, the bowl-through-torso detector).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <stop_token>

#include "core/generate/condition_schema.h"
#include "core/generate/generator_metrics.h"
#include "core/generate/generator_model.h"
#include "core/generate/synthesis_corpus.h"
#include "core/generate/wgan_trainer.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/naming/markers.h"
#include "tests/support/error_of.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

using testing_support::error_of;

// ---- schema

TEST(ConditionSchemaTest, StudySchemaIsFiveOneHotInTheSpecOrder) {
  const ConditionSchema s = ConditionSchema::study();
  EXPECT_EQ(s.dim(), 5);
  EXPECT_EQ(s.cell_count(), 6);
  EXPECT_EQ(s.encode({{"weight", "heaviest"}, {"balance", "unbalanced"}}), (std::vector<float>{0, 0, 1, 0, 1}));
  EXPECT_EQ(s.encode({{"weight", "heavy"}, {"balance", "balanced"}}), (std::vector<float>{1, 0, 0, 1, 0}));
  for (int64_t c = 0; c < s.cell_count(); ++c) EXPECT_EQ(s.cell_index(s.cell_labels(c)), c);
  EXPECT_EQ(s.cell_name(s.cell_index({{"weight", "heavier"}, {"balance", "unbalanced"}})), "heavier/unbalanced");
}

TEST(ConditionSchemaTest, ErrorsNameTheFieldAndTheAllowedValues) {
  const ConditionSchema s = ConditionSchema::study();
  const std::string bad = error_of([&] { s.encode({{"weight", "light"}, {"balance", "balanced"}}); });
  EXPECT_THAT(bad, HasSubstr("weight='light'"));
  EXPECT_THAT(bad, HasSubstr("heavy,heavier,heaviest"));
  EXPECT_THAT(error_of([&] { s.encode({{"weight", "heavy"}}); }), HasSubstr("'balance' is missing"));
  EXPECT_THAT(error_of([&] {
                s.encode({{"weight", "heavy"}, {"balance", "balanced"}, {"size", "S"}});
              }),
              HasSubstr("'size' is not part of the model's schema"));
  EXPECT_THAT(error_of([] { ConditionSchema::from_field_names({"colour"}); }), HasSubstr("'colour'"));
  EXPECT_THAT(error_of([] { ConditionSchema({{"weight", {"a", "a"}, ""}}); }), HasSubstr("twice"));
  EXPECT_THAT(error_of([] { ConditionSchema().encode({{"weight", "heavy"}}); }), HasSubstr("unconditional"));
}

TEST(ConditionSchemaTest, SizeCanBeAddedAndTheSchemaRoundTripsThroughMetadata) {
  const ConditionSchema s = ConditionSchema::from_field_names({"weight", "balance", "size"});
  EXPECT_EQ(s.dim(), 9);
  EXPECT_EQ(s.cell_count(), 24);
  std::map<std::string, std::string> m;
  s.write_metadata(m);
  EXPECT_EQ(m.at("condition.fields"), "weight,balance,size");
  EXPECT_EQ(ConditionSchema::from_metadata(m), s);
  EXPECT_TRUE(ConditionSchema::from_metadata({}).empty());
  m["condition.values.size"] = "S,S";
  EXPECT_THAT(error_of([&] { ConditionSchema::from_metadata(m); }), HasSubstr("twice"));
}

// A field with a default: a request may leave it out and gets the default;
// the default travels in the metadata and must be one of the field's values.
TEST(ConditionSchemaTest, AFieldWithADefaultMayBeLeftOut) {
  const ConditionSchema s({{"weight", {"heavy", "heaviest"}, ""}, {"size", {"S", "M", "L", "XL"}, "L"}});
  EXPECT_EQ(s.encode({{"weight", "heavy"}}), s.encode({{"weight", "heavy"}, {"size", "L"}}));
  EXPECT_EQ(s.cell_index({{"weight", "heaviest"}}), s.cell_index({{"weight", "heaviest"}, {"size", "L"}}));
  EXPECT_EQ(s.with_defaults({{"weight", "heavy"}}), (ConditionLabels{{"weight", "heavy"}, {"size", "L"}}));
  EXPECT_EQ(s.with_defaults({{"size", "S"}}), (ConditionLabels{{"size", "S"}}));  // given: kept; no default: absent
  EXPECT_THAT(error_of([&] { s.encode({{"size", "S"}}); }), HasSubstr("'weight' is missing"));
  EXPECT_THAT(s.describe(), HasSubstr("size(S,M,L,XL; default L)"));
  std::map<std::string, std::string> m;
  s.write_metadata(m);
  EXPECT_EQ(m.at("condition.default.size"), "L");
  EXPECT_EQ(m.count("condition.default.weight"), 0u);
  EXPECT_EQ(ConditionSchema::from_metadata(m), s);
  m["condition.default.size"] = "XXL";
  EXPECT_THAT(error_of([&] { ConditionSchema::from_metadata(m); }), HasSubstr("not one of its values"));
}

// The size defaults to the training trials' most common one; weight and balance stay required.
TEST(ConditionSchemaTest, TheSizeDefaultsToTheTrainingTrialsMostCommon) {
  std::vector<Trial> trials = testing_support::labelled_synthetic_carries();  // all of size M
  trials[0].labels.size = trials[1].labels.size = "XL";
  trials[2].labels.size = "S";
  const SynthesisCorpus corpus = prepare_synthesis_corpus(trials);
  std::vector<const SynthesisTrial*> train;
  for (const auto& t : corpus.trials) train.push_back(&t);
  const ConditionSchema s = with_label_defaults(ConditionSchema::from_field_names({"weight", "size"}), train);
  EXPECT_EQ(s.fields()[0].default_value, "");
  EXPECT_EQ(s.fields()[1].default_value, "M");  // M 3, XL 2, S 1
  trials[3].labels.size = "S";                  // S, M and XL twice each: the one listed first
  const SynthesisCorpus tied = prepare_synthesis_corpus(trials);
  train.clear();
  for (const auto& t : tied.trials) train.push_back(&t);
  EXPECT_EQ(with_label_defaults(ConditionSchema::from_field_names({"size"}), train).fields()[0].default_value, "S");
}

// A generated motion carries the default it was made with.
TEST(ConditionSchemaTest, AMotionMadeWithoutTheSizeCarriesItsDefault) {
  GeneratorModel model = testing_support::untrained_generator_model();
  const ConditionSchema defaulted(
      {{"weight", {"heavy", "heavier", "heaviest"}, ""}, {"balance", {"balanced", "unbalanced"}, "balanced"}});
  model.set_label_defaults(defaulted);
  const auto motions = model.generate({{"weight", "heavy"}}, 4, 1);
  EXPECT_EQ(motions.at(0).labels.at("balance"), "balanced");
  EXPECT_EQ(motions.at(0).trial.labels.balance, "balanced");
  EXPECT_THROW(model.set_label_defaults(ConditionSchema::from_field_names({"weight", "size"})), std::invalid_argument);
}

// ---- a handful of synthetic trials

struct Tiny {
  SynthesisCorpus corpus;
  std::vector<const SynthesisTrial*> train;
};

const Tiny& tiny() {
  static const Tiny t = [] {
    Tiny x;
    x.corpus = prepare_synthesis_corpus(testing_support::labelled_synthetic_carries());
    for (const auto& s : x.corpus.trials) x.train.push_back(&s);
    return x;
  }();
  return t;
}

GeneratorModel fitted_model(GanVariant variant = GanVariant::kWganGp, uint64_t init_seed = 5) {
  return testing_support::untrained_generator_model(variant, init_seed, 2);
}

// The tiny corpus as `model`'s training set, augmented x`copies` (seed 1),
// with the model's schema and normalisation.
GanTrainingSet tiny_set(GeneratorModel& model, int copies) {
  AugmentationOptions a;
  a.copies = copies;
  return build_gan_training_set(tiny().train, model.schema(), a, 1, model.normalization);
}

const ConditionLabels kHeavyBalanced = {{"weight", "heavy"}, {"balance", "balanced"}};

TEST(SynthesisDataTest, TrialsAreSampledWithTheirDuration) {
  ASSERT_EQ(tiny().corpus.trials.size(), 6u) << (tiny().corpus.rejected.empty() ? "" : tiny().corpus.rejected[0]);
  const SynthesisTrial& t = tiny().corpus.trials[0];
  EXPECT_EQ(t.features.rows(), 32);
  EXPECT_EQ(t.features.cols(), 48);
  EXPECT_NEAR(t.duration_s, 2.0, 0.4);  // moves 1.0 .. 3.0 s
  FeatureNormalization n;
  AugmentationOptions a;
  a.copies = 3;
  const GanTrainingSet set = build_gan_training_set(tiny().train, ConditionSchema::study(), a, 1, n);
  EXPECT_EQ(set.size(), 18);
  EXPECT_EQ(set.y.shape(), (Shape{18, 5}));
  EXPECT_EQ(n.features(), 48);
}

// ---- the model bundle

TEST(GeneratorModelTest, CheckpointRoundTripKeepsEverything) {
  const GeneratorModel model = fitted_model();
  const std::string path = ::testing::TempDir() + "/gen_" + std::to_string(::getpid()) + ".ckpt";
  model.save(path);
  const GeneratorModel loaded = GeneratorModel::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.schema(), model.schema());
  EXPECT_EQ(loaded.variant(), GanVariant::kWganGp);
  EXPECT_EQ(loaded.normalization, model.normalization);
  EXPECT_EQ(loaded.durations, model.durations);
  EXPECT_EQ(loaded.provenance.at("corpus"), "test");
  const Checkpoint c = model.to_checkpoint();
  EXPECT_EQ(c.metadata.at("model.kind"), "generator");
  ASSERT_NE(c.find("generator.fc.weight"), nullptr);
  ASSERT_NE(c.find("critic.fc.weight"), nullptr);
  const auto a = model.generate(kHeavyBalanced, 3, 2);
  const auto b = loaded.generate(kHeavyBalanced, 3, 2);
  EXPECT_EQ(a[1].trial.positions, b[1].trial.positions);
  Checkpoint wrong = c;
  wrong.metadata["model.kind"] = "classifier";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(wrong, "x.ckpt"); }), HasSubstr("not a generator"));
}

TEST(GeneratorModelTest, EveryOutputLayerRoundTripsThroughItsNameAndACheckpoint) {
  for (const GeneratorOutput output :
       {GeneratorOutput::kMarkers, GeneratorOutput::kRigidMarkers, GeneratorOutput::kRigidGrounded,
        GeneratorOutput::kRigidReach, GeneratorOutput::kRigidLegs}) {
    SCOPED_TRACE(to_string(output));
    EXPECT_EQ(parse_generator_output(to_string(output)), output);
    GeneratorModel model(ConditionSchema::study(), GanVariant::kWganGp, 5, output);
    GanTrainingSet set = tiny_set(model, 2);
    if (output != GeneratorOutput::kMarkers) model.fit_rigid_output(set.x);
    model.durations = fit_duration_model(tiny().train, model.schema());
    const std::string path = ::testing::TempDir() + "/gen_out_" + std::to_string(::getpid()) + ".ckpt";
    model.save(path);
    const GeneratorModel loaded = GeneratorModel::load(path);
    std::filesystem::remove(path);
    EXPECT_EQ(loaded.output(), output);
    const Checkpoint c = model.to_checkpoint();
    const bool reach = output == GeneratorOutput::kRigidReach || output == GeneratorOutput::kRigidLegs;
    EXPECT_EQ(c.find("generator.rigid.toe_floor") != nullptr, output == GeneratorOutput::kRigidGrounded || reach);
    EXPECT_EQ(c.find("generator.rigid.reach_limit") != nullptr, reach);
    EXPECT_EQ(c.find("generator.rigid.leg_limit") != nullptr, output == GeneratorOutput::kRigidLegs);
    EXPECT_EQ(model.generate(kHeavyBalanced, 3, 2)[1].trial.positions,
              loaded.generate(kHeavyBalanced, 3, 2)[1].trial.positions);
  }
  EXPECT_THAT(error_of([] { parse_generator_output("rigid"); }), HasSubstr("rigid-legs"));
}

TEST(GeneratorModelTest, GenerationIsDeterministicInMetresAndResamplesInRealTime) {
  const GeneratorModel model = fitted_model();
  const auto a = model.generate(kHeavyBalanced, 42, 3);
  const auto b = model.generate(kHeavyBalanced, 42, 3);
  const auto other = model.generate(kHeavyBalanced, 43, 3);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].trial.frames, 32);
  EXPECT_EQ(a[0].trial.markers(), kMarkerCount);
  EXPECT_EQ(a[0].trial.labels.weight, "heavy");
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(0, std::memcmp(a[i].trial.positions.data(), b[i].trial.positions.data(),
                             a[i].trial.positions.size() * sizeof(double)));
    EXPECT_EQ(a[i].duration_s, b[i].duration_s);
    EXPECT_NE(a[i].trial.positions, other[i].trial.positions);
  }
  EXPECT_NE(a[0].trial.positions, a[1].trial.positions);
  // Motion i's random draws do not depend on count (its bits may: the GEMM blocking follows the batch size).
  const auto single = model.generate(kHeavyBalanced, 42, 1);
  EXPECT_EQ(single[0].duration_s, a[0].duration_s);
  for (std::size_t k = 0; k < single[0].trial.positions.size(); ++k) {
    ASSERT_NEAR(single[0].trial.positions[k], a[0].trial.positions[k], 1e-4);
  }
  // Metres: the normalisation is undone, so values are near the data's scale (bowl height ~0.75 m).
  const int64_t bowl = a[0].trial.marker_index("BOWL");
  EXPECT_LT(std::abs(a[0].trial.at(0, bowl, 2)), 20.0);
  EXPECT_GT(a[0].duration_s, 0.0);
  const auto rt = model.generate(kHeavyBalanced, 42, 1, 100.0);
  EXPECT_EQ(rt[0].trial.frames, static_cast<int64_t>(std::floor(a[0].duration_s * 100.0)) + 1);
  EXPECT_DOUBLE_EQ(rt[0].trial.frame_rate_hz, 100.0);
  for (int axis = 0; axis < 3; ++axis) EXPECT_DOUBLE_EQ(rt[0].trial.at(0, 0, axis), single[0].trial.at(0, 0, axis));
  EXPECT_THAT(error_of([&] {
                model.generate({{"weight", "light"}, {"balance", "balanced"}}, 1, 1);
              }),
              HasSubstr("heavy,heavier,heaviest"));
}

TEST(GeneratorModelTest, TruncatedLatentRedrawsEveryComponentOutsideTheThreshold) {
  for (const double t : {0.1, 0.5, 2.0}) {
    Rng rng(11), reference(11);
    const std::vector<float> z = draw_latent(rng, 1000, t);
    ASSERT_EQ(z.size(), 1000u);
    for (std::size_t j = 0; j < z.size(); ++j) {
      double v = standard_normal(reference);
      while (std::abs(v) > t) v = standard_normal(reference);  // the same stream, redrawn
      ASSERT_EQ(z[j], static_cast<float>(v)) << "t " << t << " component " << j;
      ASSERT_LE(std::abs(z[j]), t);
    }
    EXPECT_EQ(rng(), reference()) << "both streams consumed the same draws";
  }
  // 0: the plain normal, some components far outside 0.5.
  Rng rng(11), reference(11);
  const std::vector<float> plain = draw_latent(rng, 1000, 0);
  float largest = 0;
  for (const float v : plain) {
    EXPECT_EQ(v, static_cast<float>(standard_normal(reference)));
    largest = std::max(largest, std::abs(v));
  }
  EXPECT_GT(largest, 2.0f);
}

TEST(GeneratorModelTest, TruncationIsZeroOrWithinItsBounds) {
  for (const double ok : {0.0, kMinTruncation, 0.5, kMaxTruncation}) {
    EXPECT_NO_THROW(check_truncation(ok, "truncation")) << ok;
  }
  for (const double bad :
       {-0.5, 0.05, 10.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(error_of([&] { check_truncation(bad, "request.truncation"); }),
                HasSubstr("request.truncation: must be 0 (no truncation) or in [0.1, 10]"))
        << bad;
  }
  const GeneratorModel model = fitted_model();
  EXPECT_THAT(error_of([&] { model.generate(kHeavyBalanced, 1, 1, 0, 0.01); }), HasSubstr("truncation"));
}

TEST(GeneratorModelTest, DefaultTruncationIsStoredServedAndOverridable) {
  GeneratorModel model = fitted_model();
  const auto plain = model.generate(kHeavyBalanced, 42, 2);
  const auto truncated = model.generate(kHeavyBalanced, 42, 2, 0, 0.5);
  EXPECT_NE(plain[0].trial.positions, truncated[0].trial.positions);
  model.default_truncation = 0.5;
  EXPECT_EQ(model.generate(kHeavyBalanced, 42, 2)[1].trial.positions, truncated[1].trial.positions);
  EXPECT_EQ(model.generate(kHeavyBalanced, 42, 2, 0, 0.0)[1].trial.positions, plain[1].trial.positions)
      << "an explicit 0 turns the model's default off";
  EXPECT_EQ(model.generate_each({kHeavyBalanced, kHeavyBalanced}, 42)[1].trial.positions, truncated[1].trial.positions);

  Checkpoint c = model.to_checkpoint();
  EXPECT_EQ(c.metadata.at("generator.truncation"), "0.5");
  EXPECT_EQ(GeneratorModel::from_checkpoint(c, "t.ckpt").default_truncation, 0.5);
  c.metadata.erase("generator.truncation");  // a checkpoint from before truncation existed
  EXPECT_EQ(GeneratorModel::from_checkpoint(c, "t.ckpt").default_truncation, 0.0);
  c.metadata["generator.truncation"] = "0.01";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(c, "t.ckpt"); }),
              AllOf(HasSubstr("t.ckpt"), HasSubstr("generator.truncation")));
  c.metadata["generator.truncation"] = "half";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(c, "t.ckpt"); }), HasSubstr("not a number"));
  model.default_truncation = -1;
  EXPECT_THAT(error_of([&] { model.to_checkpoint(); }), HasSubstr("generator.truncation"));
}

// A motion term on the tiny fixture: small weights on every bowl feature.
DurationRegression small_motion_term() {
  DurationRegression r;
  r.weights.assign(static_cast<std::size_t>(kDurationFeatures), 0.002);
  r.feature_mean.assign(static_cast<std::size_t>(kDurationFeatures), 0.0);
  r.lambda = 1;
  r.residual_std_log = 0;  // so a duration is exactly its motion's prediction
  r.cv_rmse_log = 0.1;
  r.cv_rmse_log_cell_only = 0.2;
  r.folds = 2;
  return r;
}

TEST(GeneratorModelTest, DurationMotionTermFollowsTheMotionCentredOnTheGenerator) {
  GeneratorModel model = fitted_model();
  model.durations.set_motion_term(small_motion_term());
  model.calibrate_duration_motion_term(7, 64);
  const DurationRegression& term = model.durations.motion_term();
  ASSERT_EQ(term.generated_offset_log.size(), 6u);
  const int64_t cell = model.schema().cell_index(kHeavyBalanced);
  // calibrate used motion i of cell c from derive_seed(derive_seed(7, c), i), as generate(seed = derive_seed(7, c)).
  const auto motions = model.generate(kHeavyBalanced, derive_seed(7, static_cast<uint64_t>(cell)), 64);
  double mean_offset = 0;
  bool differ = false;
  for (const auto& m : motions) {
    FeatureMatrix f = to_feature_matrix(m.trial);
    model.normalization.apply(f);
    const double offset = term.offset_log(f.data());
    mean_offset += offset / 64;
    // With no residual spread the duration is the cell mean plus the centred offset (unless clamped).
    const double expected = std::exp(model.durations.mean_log(cell) + offset - term.generated_offset_log[cell]);
    if (m.duration_s > expected * 0.999 && m.duration_s < expected * 1.001) continue;
    EXPECT_TRUE(m.duration_s == model.durations.sample(cell, -100) || m.duration_s == model.durations.sample(cell, 100))
        << m.duration_s << " vs " << expected << " (only a clamped duration may differ)";
  }
  for (std::size_t i = 1; i < motions.size(); ++i) differ = differ || motions[i].duration_s != motions[0].duration_s;
  EXPECT_TRUE(differ) << "durations follow the motions";
  EXPECT_NEAR(mean_offset, term.generated_offset_log[cell], 1e-4) << "centred on the generator's own motions";

  // Round trip through the checkpoint, and malformed metadata.
  Checkpoint c = model.to_checkpoint();
  EXPECT_EQ(c.metadata.at("duration.motion.model"), "ridge-on-normalised-features");
  EXPECT_EQ(GeneratorModel::from_checkpoint(c, "d.ckpt").durations, model.durations);
  Checkpoint bad = c;
  bad.metadata["duration.motion.weights"] = "1,2,3";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(bad, "d.ckpt"); }),
              AllOf(HasSubstr("d.ckpt"), HasSubstr("duration.motion.weights")));
  bad = c;
  bad.metadata["duration.motion.model"] = "oracle";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(bad, "d.ckpt"); }), HasSubstr("unknown model 'oracle'"));
  bad = c;
  bad.metadata["duration.motion.generated_offset_log"] = "0.1";
  EXPECT_THAT(error_of([&] { GeneratorModel::from_checkpoint(bad, "d.ckpt"); }),
              HasSubstr("duration.motion.generated_offset_log"));
  // Without the motion term keys, the cell model alone (older checkpoints).
  for (auto it = c.metadata.begin(); it != c.metadata.end();) {
    it = it->first.rfind("duration.motion.", 0) == 0 ? c.metadata.erase(it) : std::next(it);
  }
  EXPECT_FALSE(GeneratorModel::from_checkpoint(c, "d.ckpt").durations.motion_term().active());
}

TEST(GeneratorModelTest, FittedDurationModelLearnsItsMotionTermFromTwoParticipants) {
  GeneratorModel model = fitted_model();
  const DurationModel cell_only = fit_duration_model(tiny().train, model.schema());
  EXPECT_FALSE(cell_only.motion_term().active());
  const DurationModel with_term = fit_duration_model(tiny().train, model.schema(), &model.normalization);
  // Two participants: two folds ran (the term is active only if it beat the cell means on them).
  EXPECT_EQ(with_term.motion_term().folds, 2);
  EXPECT_GT(with_term.motion_term().cv_rmse_log_cell_only, 0.0);
  EXPECT_LE(with_term.motion_term().cv_rmse_log, with_term.motion_term().cv_rmse_log_cell_only);
}

// ---- training

// The generic loop is core/train/gan_trainer_test.cpp's. Here: the model's
// variant picks the loss, and a training checkpoint (the model and both
// optimizers' state) loads as the model and as the state.
TEST(WganTrainerTest, VariantPicksTheLossAndTheTrainingCheckpointLoadsAsTheModel) {
  for (GanVariant v : {GanVariant::kWganGp, GanVariant::kDcgan}) {
    GeneratorModel model = fitted_model(v);
    const GanTrainingSet set = tiny_set(model, 2);
    GanTrainingOptions o;
    o.epochs = 1;
    o.batch_size = 4;
    o.n_critic = 1;
    GanResumeState saved;
    const GanTrainingResult r =
        train_gan(model, set, o, {}, {}, [&](const TrainingProgress&, const GanResumeState& s) { saved = s; });
    EXPECT_EQ(r.critic_steps, 3);  // 12 samples / 4 per batch
    EXPECT_EQ(r.history.back().metrics.at("gradient_penalty") > 0, v != GanVariant::kDcgan) << to_string(v);
    EXPECT_FALSE(model.generator().training());

    Checkpoint c = model.to_checkpoint();
    saved.append_to(c);
    const Checkpoint parsed = parse_checkpoint(serialize_checkpoint(c), "training.ckpt");
    EXPECT_NO_THROW(GeneratorModel::from_checkpoint(parsed, "training.ckpt"));  // the model ignores the optimizer
    EXPECT_EQ(GanResumeState::from_checkpoint(parsed).critic.steps, 3);
    EXPECT_TRUE(GanResumeState::from_checkpoint(model.to_checkpoint()).empty());

    o.mismatch_margin = 0.5;
    o.mismatch_weight = 0.5;
    const std::string margin = error_of([&] { train_gan(model, set, o); });
    EXPECT_EQ(margin.find("is for the WGAN-GP") != std::string::npos, v == GanVariant::kDcgan) << margin;
  }
}

TEST(WganTrainerTest, MatchingAwareCriticLearnsToReadTheCondition) {
  GeneratorModel model = fitted_model();
  const GanTrainingSet set = tiny_set(model, 2);
  GanTrainingOptions o;
  o.batch_size = 4;
  o.n_critic = 1000;  // the critic alone learns
  o.learning_rate = 1e-3;
  o.epochs = 1;
  const GanTrainingResult plain = train_gan(model, set, o);
  EXPECT_EQ(plain.history.back().metrics.at("mismatch_gap"), 0.0);  // w = 0: no extra pass

  o.mismatch_weight = 0.5;
  o.epochs = 40;
  const GanTrainingResult r = train_gan(model, set, o);
  const double first = r.history.front().metrics.at("mismatch_gap");
  const double last = r.history.back().metrics.at("mismatch_gap");
  EXPECT_TRUE(std::isfinite(first));
  // Real motions score higher with their own condition than with a wrong one.
  EXPECT_GT(last, 0.0);
  EXPECT_GT(last, first);

  // The hinge form learns the same ordering but stops widening it near the margin.
  GeneratorModel hinged = fitted_model();
  o.mismatch_margin = 0.05;
  const GanTrainingResult h = train_gan(hinged, set, o);
  const double hinge_last = h.history.back().metrics.at("mismatch_gap");
  EXPECT_GT(hinge_last, 0.0);
  EXPECT_LT(hinge_last, last);
}

TEST(WganTrainerTest, AuxiliaryClassifierLearnsTheCellsAndSteersTheGenerator) {
  GanTrainingOptions o;
  o.batch_size = 12;  // the whole tiny set (6 trials, one per cell, x2)
  o.n_critic = 1;
  o.learning_rate = 1e-3;
  GeneratorModel plain_model = fitted_model();
  const GanTrainingSet set = tiny_set(plain_model, 2);
  ASSERT_GE(std::set<int64_t>(set.cells.begin(), set.cells.end()).size(), 2u);
  o.epochs = 1;
  const GanTrainingResult plain = train_gan(plain_model, set, o);
  EXPECT_EQ(plain.history.back().metrics.at("aux_loss_real"), 0.0);  // a = 0: no classifier
  EXPECT_EQ(plain.history.back().metrics.at("aux_accuracy_fake"), 0.0);

  // One step from the same start: the classifier's term changes the generator's update.
  GeneratorModel one_step = fitted_model();
  o.aux_classifier_weight = 50;
  train_gan(one_step, set, o);
  EXPECT_FALSE(
      (one_step.generator().parameters().front().vec() == plain_model.generator().parameters().front().vec()).all());

  GeneratorModel model = fitted_model();
  o.epochs = 120;
  const GanTrainingResult r = train_gan(model, set, o);
  ASSERT_EQ(r.history.size(), 120u);
  auto mean_of = [&r](const char* metric, std::size_t from, std::size_t to) {
    double sum = 0;
    for (std::size_t i = from; i < to; ++i) sum += r.history[i].metrics.at(metric);
    return sum / static_cast<double>(to - from);
  };
  // The classifier learns the real cells (cross-entropy from about ln 6) ...
  EXPECT_LT(mean_of("aux_loss_real", 80, 120), 0.5 * mean_of("aux_loss_real", 0, 10));
  // ... and the generator learns to make motions it names as the asked cell
  // (measured: 0.22 over the first 40 epochs, 0.55 over the last 40; chance 1/6).
  EXPECT_GT(mean_of("aux_accuracy_fake", 80, 120), mean_of("aux_accuracy_fake", 0, 40) + 0.15);
}

TEST(WganTrainerTest, AuxiliaryClassifierWeightIsValidated) {
  GeneratorModel model = fitted_model();
  const GanTrainingSet set = tiny_set(model, 1);
  GanTrainingOptions o;
  o.epochs = 1;
  o.batch_size = 4;
  for (double w : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    o.aux_classifier_weight = w;
    EXPECT_THROW(train_gan(model, set, o), std::invalid_argument) << w;
  }
  GeneratorModel unconditional(ConditionSchema(), GanVariant::kWganGp, 5);
  const GanTrainingSet plain = tiny_set(unconditional, 1);
  o.aux_classifier_weight = 1;
  EXPECT_THROW(train_gan(unconditional, plain, o), std::invalid_argument);
}

// The torso clearance term runs in a training step, reports its epoch mean,
// and its weight is checked.
TEST(WganTrainerTest, ClearanceTermIsReportedAndItsWeightValidated) {
  GeneratorModel model = fitted_model();
  const GanTrainingSet set = tiny_set(model, 1);
  GanTrainingOptions o;
  o.epochs = 1;
  o.batch_size = 4;
  o.n_critic = 1;
  o.clearance_weight = 0.5;
  const GanTrainingResult r = train_gan(model, set, o);
  const double clearance = r.history.back().metrics.at("torso_clearance_loss");
  EXPECT_TRUE(std::isfinite(clearance));
  EXPECT_GE(clearance, 0.0);
  for (double w : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    o.clearance_weight = w;
    EXPECT_THROW(train_gan(model, set, o), std::invalid_argument) << w;
  }
}

// train_gan checks every training option against the hyperparameter table's range, with its message.
TEST(WganTrainerTest, TrainingOptionsAreCheckedAgainstTheHyperparameterTable) {
  GeneratorModel model = fitted_model();
  const GanTrainingSet set = tiny_set(model, 1);
  for (const GanHyperparameter& h : kGanHyperparameters) {
    GanTrainingOptions o;
    o.epochs = 1;
    o.batch_size = 4;
    const double outside = h.max + (h.integer ? 1 : h.max * 0.5 + 1);
    if (!with_training_member(
            o, h.name, [outside](auto& member) { member = static_cast<std::decay_t<decltype(member)>>(outside); })) {
      continue;  // a run option (augmentation, split), not the trainer's
    }
    try {
      train_gan(model, set, o);
      ADD_FAILURE() << h.name << " = " << outside << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr(std::string(h.name) + " must be in " + gan_range_text(h))) << h.name;
    }
  }
}

TEST(WganTrainerTest, MismatchWeightIsValidated) {
  GeneratorModel model = fitted_model();
  const GanTrainingSet set = tiny_set(model, 1);
  GanTrainingOptions o;
  o.epochs = 1;
  o.batch_size = 4;
  for (double w : {-0.1, 1.0, 2.0}) {
    o.mismatch_weight = w;
    EXPECT_THROW(train_gan(model, set, o), std::invalid_argument) << w;
  }
  GeneratorModel unconditional(ConditionSchema(), GanVariant::kWganGp, 5);
  const GanTrainingSet plain = tiny_set(unconditional, 1);
  o.mismatch_weight = 0.5;
  try {
    train_gan(unconditional, plain, o);
    FAIL() << "an unconditional model was trained with a mismatch term";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("conditional"));
  }
}

// ---- metrics

TEST(GeneratorMetricsTest, NearestNeighbourDistancesAreRootMeanSquarePerValue) {
  Eigen::MatrixXf references(3, 4), queries(2, 4);
  references << 0, 0, 0, 0,  //
      1, 1, 1, 1,            //
      5, 5, 5, 5;
  queries << 1, 1, 1, 3,  // nearest: the row of ones, squared distance 4 over 4 values -> 1
      0, 0, 0, 0;         // a copy of a reference -> 0
  const std::vector<double> d = nearest_neighbour_distances(queries, references);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], 1.0, 1e-6);
  EXPECT_NEAR(d[1], 0.0, 1e-6);
  EXPECT_THROW(nearest_neighbour_distances(queries, Eigen::MatrixXf(0, 4)), std::invalid_argument);
}

TEST(GeneratorMetricsTest, BowlThroughTorsoIsImpossible) {
  Trial t = make_synthetic_carry();
  EXPECT_EQ(bowl_inside_torso_frame(t), -1);
  EXPECT_EQ(plausibility({t}).impossible_rate, 0.0);
  // Move the bowl into the middle of the torso for a few frames.
  const int64_t bowl = t.marker_index("BOWL");
  for (int64_t f = 200; f < 210; ++f) {
    for (int axis = 0; axis < 3; ++axis) {
      double centre = 0;
      for (const char* m : {"LSHO", "RSHO", "LASI", "RASI", "LPSI", "RPSI"}) centre += t.at(f, t.marker_index(m), axis);
      t.at(f, bowl, axis) = centre / 6;
    }
  }
  EXPECT_EQ(bowl_inside_torso_frame(t), 200);
  EXPECT_EQ(plausibility({t, make_synthetic_carry()}).impossible_rate, 0.5);
}

}  // namespace
}  // namespace motion
