// Classify's engine work for one request or a batch of many: every window of
// every request grouped by the classifier that reads it, each classifier's
// windows in one forward pass with the batch-invariant GEMM
// (core/ops/gemm_invariant.h), so a sequence classified in a batch gets, bit
// for bit, what it gets alone (and what ClassifyStream gives for the same window).
#pragma once

#include <memory>
#include <vector>

#include "core/mocap/preprocessing/sampling.h"
#include "motion/v1/motion.pb.h"
#include "server/trial_classification.h"

namespace motion::server {

// One Classify request, checked and preprocessed: per sequence, each served
// classifier with the window it reads.
struct PreparedClassify {
  struct Window {
    std::shared_ptr<const ServedClassifier> classifier;
    FeatureMatrix features;
  };
  std::vector<std::vector<Window>> sequences;
  std::vector<std::shared_ptr<const ServedClassifier>> used;  // every classifier once, for the metrics
};

// probabilities[sequence][window] of one request.
using RequestProbabilities = std::vector<std::vector<std::vector<double>>>;

// Every request's probabilities, in order.
std::vector<RequestProbabilities> classify_windows(const std::vector<const PreparedClassify*>& requests);

// The response from a request's probabilities; throws NonFiniteOutputError for a non-finite one.
void answer_classify(const v1::ClassifyRequest& request, const PreparedClassify& prepared,
                     const RequestProbabilities& probabilities, v1::ClassifyResponse& response);

}  // namespace motion::server
