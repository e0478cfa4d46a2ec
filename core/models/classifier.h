// The study's hierarchical motion classifier (chapter 5.4, spec/architectures.md).
//
// Input (B, 32, 48) in normalised units. One branch per marker cluster
// (upper 21, centre 15, lower 21 channels):
//   conv 8 k3 d2 p2 + ReLU, maxpool 2 | conv 8 k3 d2 p2 + ReLU, maxpool 2 |
//   conv 8 k3 d1 p1 + ReLU, maxpool 2, flatten (32)
// then concat (96), dense 24 + ReLU, dropout 0.5 (training only), dense
// n_classes (logits). Parameter names as PyTorch: branches.{0,1,2}.c{1,2,3}, fc, out.
// With bowl_branch (beyond the reference network; the generator evaluation's
// recognizer, which must see the bowl): a fourth branch of the same shape
// over LHND RHND BOWL (9 channels), branches.3, and dense 128 -> 24.
#pragma once

#include <memory>
#include <vector>

#include "core/nn/layers.h"

namespace motion {

template <typename T>
class ClassifierBranch : public Module<T> {
 public:
  ClassifierBranch(int64_t in_channels, Rng& rng);
  Tensor<T> forward(const Tensor<T>& x) const;  // (B, C, 32) -> (B, 32)
  std::shared_ptr<Conv1d<T>> c1, c2, c3;
};

template <typename T>
class Classifier : public Module<T> {
 public:
  static constexpr int64_t kFrames = 32;
  Classifier(int64_t n_classes, Rng& rng, T dropout = T(0.5), bool bowl_branch = false);
  // x (B, 32, 48) -> logits (B, n_classes). Dropout draws from `rng` when training.
  Tensor<T> forward(const Tensor<T>& x, Rng& rng) const;
  Tensor<T> forward(const Tensor<T>& x) const;  // eval-mode convenience (no dropout)
  // The 96 (128 with the bowl branch) features before the dense layers.
  Tensor<T> features(const Tensor<T>& x) const;
  int64_t n_classes() const { return n_classes_; }

  std::vector<std::shared_ptr<ClassifierBranch<T>>> branches;
  std::shared_ptr<Linear<T>> fc, out;

 private:
  int64_t n_classes_;
  T dropout_;
};

// The baseline: one LSTM layer (hidden 32) over the 48-feature frames, last
// hidden state -> dense n_classes. Names: lstm.*, out.*.
template <typename T>
class LstmClassifier : public Module<T> {
 public:
  LstmClassifier(int64_t n_classes, Rng& rng, int64_t hidden = 32);
  Tensor<T> forward(const Tensor<T>& x) const;
  std::shared_ptr<Lstm<T>> lstm;
  std::shared_ptr<Linear<T>> out;
};

}  // namespace motion
