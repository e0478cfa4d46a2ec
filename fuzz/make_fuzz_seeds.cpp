// Writes the generated seed corpora of the fuzz harnesses (scripts/fuzz.sh
// adds the real files of ../shared/data): small valid inputs of every format,
// from the synthetic carry, so mutations start from the structure.
//   make_fuzz_seeds OUT_DIR    -> OUT_DIR/<harness>/<seed>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "core/classify/classifier_model.h"
#include "core/io/checkpoint.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/vicon_csv.h"
#include "server/convert.h"

namespace fs = std::filesystem;
using namespace motion;

namespace {

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

Trial carry(double seconds, double rate_hz, uint64_t seed) {
  SyntheticCarryOptions o;
  o.duration_s = seconds;
  o.rate_hz = rate_hz;
  o.seed = seed;
  return make_synthetic_carry(o);
}

void classify_seeds(const fs::path& dir) {
  v1::ClassifyRequest raw;
  *raw.add_sequences() = server::to_sequence(carry(2.5, 60, 1));
  put(dir, "raw.pb", raw.SerializeAsString());
  const ClassificationPreprocessing preprocessing;
  v1::ClassifyRequest window;
  window.set_input_kind(v1::INPUT_KIND_SAMPLED_WINDOW);
  *window.add_sequences() = server::to_sequence(prepare_for_classification(carry(2.5, 60, 2), preprocessing).sampled);
  put(dir, "window.pb", window.SerializeAsString());
  v1::ClassifyRequest gaps = raw;
  for (int i = 300; i < 900; ++i) gaps.mutable_sequences(0)->set_positions(i, NAN);
  (*gaps.mutable_marker_aliases())["RFIN"] = "RHND";
  put(dir, "gaps.pb", gaps.SerializeAsString());
}

void checkpoint_seeds(const fs::path& whole, const fs::path& resealed) {
  Checkpoint tiny;
  tiny.metadata["model.kind"] = "classifier";
  tiny.metadata["classifier.task"] = "balance";
  tiny.tensors.emplace_back("w", TensorF::full({2, 3}, 0.5f));
  ClassifierModel model(Task::kBalance, ClassifierArchitecture::kHierarchical, 3);
  model.normalization =
      FeatureNormalization::fit({prepare_for_classification(carry(2.5, 60, 3), model.preprocessing).features,
                                 prepare_for_classification(carry(2.5, 60, 4), model.preprocessing).features});
  for (const auto& [name, c] : {std::pair{"tiny.ckpt", tiny}, std::pair{"classifier.ckpt", model.to_checkpoint()}}) {
    const std::string bytes = serialize_checkpoint(c);
    put(whole, name, bytes);
    put(resealed, name, bytes.substr(0, bytes.size() - 4));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  const Trial short_carry = carry(1.0, 30, 5);
  std::ostringstream csv;
  write_vicon_csv(csv, short_carry);
  put(out / "vicon_csv", "carry.csv", csv.str());
  put(out / "c3d", "carry.c3d", write_c3d(short_carry));
  put(out / "trial_json", "carry.json", write_trial_json(short_carry));
  put(out / "marker_aliases", "aliases.csv", "# lab,canonical\nP07:RFIN,RHND\nLFIN , LHND\n\xEF\xBB\xBFX,BOWL\n");
  classify_seeds(out / "classify_request");
  checkpoint_seeds(out / "checkpoint", out / "checkpoint_resealed");
  std::cout << "seeds written under " << out << "\n";
  return 0;
}
