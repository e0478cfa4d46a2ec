#include "tests/support/generator_fixtures.h"

#include <Eigen/Core>
#include <string>

#include "core/generate/wgan_trainer.h"
#include "core/mocap/dataset/synthetic_carry.h"

namespace motion::testing_support {

std::vector<Trial> labelled_synthetic_carries() {
  std::vector<Trial> out;
  const char* weights[] = {"heavy", "heavier", "heaviest"};
  const char* balances[] = {"balanced", "unbalanced"};
  for (int i = 0; i < 6; ++i) {
    SyntheticCarryOptions o;
    o.id = "T" + std::to_string(i);
    o.rate_hz = 60;
    o.duration_s = 4.0;
    o.move_end_s = 3.0 + 0.1 * i;
    o.bowl_end = Eigen::Vector3d(1.8 + 0.05 * i, 0.3, 0.75);
    o.seed = static_cast<uint64_t>(i + 1);
    Trial t = make_synthetic_carry(o);
    t.labels.participant = i < 4 ? "P01" : "P02";
    t.labels.weight = weights[i % 3];
    t.labels.balance = balances[i % 2];
    t.labels.size = "M";
    out.push_back(t);
  }
  return out;
}

GeneratorModel untrained_generator_model(GanVariant variant, uint64_t init_seed, int augment_copies) {
  const SynthesisCorpus corpus = prepare_synthesis_corpus(labelled_synthetic_carries());
  std::vector<const SynthesisTrial*> train;
  for (const auto& t : corpus.trials) train.push_back(&t);
  GeneratorModel model(ConditionSchema::study(), variant, init_seed);
  AugmentationOptions a;
  a.copies = augment_copies;
  build_gan_training_set(train, model.schema(), a, 1, model.normalization);
  model.durations = fit_duration_model(train, model.schema());
  model.provenance["corpus"] = "test";
  return model;
}

GeneratorModel untrained_scene_generator_model(uint64_t init_seed) {
  const SynthesisCorpus corpus = prepare_synthesis_corpus(labelled_synthetic_carries());
  std::vector<const SynthesisTrial*> train;
  for (const auto& t : corpus.trials) train.push_back(&t);
  const ConditionSchema study = ConditionSchema::study();
  const ConditionSchema schema(study.fields(), {{"bowl_end_x_m", -3, 3, 1},
                                                {"bowl_end_y_m", -3, 3, 0},
                                                {"start_table_height_m", 0.55, 1.05, 0.75},
                                                {"end_table_height_m", 0.55, 1.05, 0.75}});
  GeneratorModel model(schema, GanVariant::kWganGp, init_seed);
  AugmentationOptions a;
  a.copies = 2;
  build_gan_training_set(train, model.schema(), a, 1, model.normalization);
  model.durations = fit_duration_model(train, ConditionSchema::study());
  DurationDistanceTerm distance;
  distance.slope = 0.5;
  distance.residual_std_log = 0.1;
  distance.fitted = true;
  model.durations.set_distance_term(distance);
  model.provenance["corpus"] = "test";
  return model;
}

}  // namespace motion::testing_support
