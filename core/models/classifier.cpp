#include "core/models/classifier.h"

#include <stdexcept>
#include <string>

#include "core/mocap/naming/markers.h"
#include "core/ops/activation.h"
#include "core/ops/dropout.h"
#include "core/ops/pooling.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
ClassifierBranch<T>::ClassifierBranch(int64_t in_channels, Rng& rng) {
  c1 = this->register_module("c1", std::make_shared<Conv1d<T>>(in_channels, 8, 3, Conv1dOptions{1, 2, 2}, rng));
  c2 = this->register_module("c2", std::make_shared<Conv1d<T>>(8, 8, 3, Conv1dOptions{1, 2, 2}, rng));
  c3 = this->register_module("c3", std::make_shared<Conv1d<T>>(8, 8, 3, Conv1dOptions{1, 1, 1}, rng));
}

template <typename T>
Tensor<T> ClassifierBranch<T>::forward(const Tensor<T>& x) const {
  Tensor<T> h = max_pool1d(relu(c1->forward(x)), 2, 2);
  h = max_pool1d(relu(c2->forward(h)), 2, 2);
  h = max_pool1d(relu(c3->forward(h)), 2, 2);
  return reshape(h, {h.size(0), -1});
}

namespace {
// Columns of LHND, RHND and BOWL (markers 11, 12, 15).
const std::vector<int64_t>& bowl_branch_features() {
  static const std::vector<int64_t> columns = {33, 34, 35, 36, 37, 38, 45, 46, 47};
  return columns;
}
}  // namespace

template <typename T>
Classifier<T>::Classifier(int64_t n_classes, Rng& rng, T dropout, bool bowl_branch)
    : n_classes_(n_classes), dropout_(dropout) {
  if (n_classes < 2) throw std::invalid_argument("Classifier needs at least 2 classes");
  const MarkerCluster clusters[] = {MarkerCluster::kUpper, MarkerCluster::kCentre, MarkerCluster::kLower};
  for (int i = 0; i < 3; ++i) {
    const auto width = static_cast<int64_t>(cluster_features(clusters[i]).size());
    branches.push_back(
        this->register_module("branches." + std::to_string(i), std::make_shared<ClassifierBranch<T>>(width, rng)));
  }
  if (bowl_branch) {
    branches.push_back(this->register_module(
        "branches.3", std::make_shared<ClassifierBranch<T>>(static_cast<int64_t>(bowl_branch_features().size()), rng)));
  }
  fc = this->register_module("fc", std::make_shared<Linear<T>>(32 * static_cast<int64_t>(branches.size()), 24, rng));
  out = this->register_module("out", std::make_shared<Linear<T>>(24, n_classes, rng));
}

template <typename T>
Tensor<T> Classifier<T>::features(const Tensor<T>& x) const {
  if (x.dim() != 3 || x.size(1) != kFrames || x.size(2) != kFeatureCount) {
    throw std::invalid_argument("Classifier expects (B, 32, 48), got " + shape_to_string(x.shape()));
  }
  const Tensor<T> channels = transpose(x, 1, 2);  // (B, 48, 32)
  const MarkerCluster clusters[] = {MarkerCluster::kUpper, MarkerCluster::kCentre, MarkerCluster::kLower};
  std::vector<Tensor<T>> parts;
  for (int i = 0; i < 3; ++i) {
    parts.push_back(
        branches[static_cast<std::size_t>(i)]->forward(index_select(channels, 1, cluster_features(clusters[i]))));
  }
  if (branches.size() > 3) parts.push_back(branches[3]->forward(index_select(channels, 1, bowl_branch_features())));
  return concat(parts, 1);
}

template <typename T>
Tensor<T> Classifier<T>::forward(const Tensor<T>& x, Rng& rng) const {
  const Tensor<T> h = relu(fc->forward(features(x)));
  return out->forward(dropout(h, dropout_, this->training(), rng));
}

template <typename T>
Tensor<T> Classifier<T>::forward(const Tensor<T>& x) const {
  const Tensor<T> h = relu(fc->forward(features(x)));
  if (this->training() && dropout_ > T(0)) {
    throw std::logic_error("Classifier::forward without an Rng in training mode with dropout");
  }
  return out->forward(h);
}

template <typename T>
LstmClassifier<T>::LstmClassifier(int64_t n_classes, Rng& rng, int64_t hidden) {
  lstm = this->register_module("lstm", std::make_shared<Lstm<T>>(kFeatureCount, hidden, rng));
  out = this->register_module("out", std::make_shared<Linear<T>>(hidden, n_classes, rng));
}

template <typename T>
Tensor<T> LstmClassifier<T>::forward(const Tensor<T>& x) const {
  return out->forward(lstm->forward(x).h);
}

template class ClassifierBranch<float>;
template class ClassifierBranch<double>;
template class Classifier<float>;
template class Classifier<double>;
template class LstmClassifier<float>;
template class LstmClassifier<double>;

}  // namespace motion
