#include "server/classify_batch.h"

#include <map>

#include "core/ops/gemm_invariant.h"

namespace motion::server {
namespace {

// Where a window's probabilities go: request, sequence, window.
struct Slot {
  std::size_t request, sequence, window;
};

}  // namespace

std::vector<RequestProbabilities> classify_windows(const std::vector<const PreparedClassify*>& requests) {
  std::vector<RequestProbabilities> out(requests.size());
  std::map<const ServedClassifier*, std::vector<Slot>> by_classifier;
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const auto& sequences = requests[r]->sequences;
    out[r].resize(sequences.size());
    for (std::size_t s = 0; s < sequences.size(); ++s) {
      out[r][s].resize(sequences[s].size());
      for (std::size_t w = 0; w < sequences[s].size(); ++w) {
        by_classifier[sequences[s][w].classifier.get()].push_back({r, s, w});
      }
    }
  }
  const BatchInvariantGemm invariant;
  for (const auto& [classifier, slots] : by_classifier) {
    std::vector<FeatureMatrix> windows;
    windows.reserve(slots.size());
    for (const Slot& at : slots) windows.push_back(requests[at.request]->sequences[at.sequence][at.window].features);
    std::vector<std::vector<double>> p = classifier->model->window_probabilities(windows);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      out[slots[i].request][slots[i].sequence][slots[i].window] = std::move(p[i]);
    }
  }
  return out;
}

void answer_classify(const v1::ClassifyRequest& request, const PreparedClassify& prepared,
                     const RequestProbabilities& probabilities, v1::ClassifyResponse& response) {
  for (std::size_t s = 0; s < prepared.sequences.size(); ++s) {
    v1::SequenceResult* out = response.add_results();
    out->set_id(request.sequences(static_cast<int>(s)).id());
    for (std::size_t w = 0; w < prepared.sequences[s].size(); ++w) {
      const ServedClassifier& c = *prepared.sequences[s][w].classifier;
      fill_task_result(c, c.model->classification(probabilities[s][w]), out->add_results());
    }
  }
}

}  // namespace motion::server
