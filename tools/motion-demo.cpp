// motion-demo: a small training run on the engine, printing a falling loss.
//
// Until the service exists this is what `scripts/run.sh` runs. It learns a
// two-class problem on synthetic (B, C, T) sequences (class 0: slow waves,
// class 1: fast waves, both with random phase, amplitude and noise) with
//
//   conv1d(C -> F, K=5, padding 2) + bias -> relu -> max_pool1d(2) -> linear(F*T/2 -> 2)
//
// trained by softmax cross-entropy and a hand-written Adam (bias-corrected,
// as PyTorch's) on leaf parameters. It uses only motion:: ops and
// motion::backward; there is no nn/optim module yet.
//
//   motion-demo [--epochs N] [--threads N] [--seed N]
//
// Exits 1 if the final training loss is not below the initial one.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/ops/ops.h"
#include "core/parallel/thread_pool.h"

namespace {

using motion::TensorF;

constexpr int64_t kChannels = 4;
constexpr int64_t kLength = 32;
constexpr int64_t kFilters = 16;
constexpr int64_t kKernel = 5;
constexpr int64_t kPooled = kLength / 2;
constexpr int64_t kClasses = 2;
constexpr int64_t kTrainSize = 2048;
constexpr int64_t kTestSize = 512;
constexpr int64_t kBatch = 32;
constexpr double kLearningRate = 0.002;

struct Options {
  int epochs = 15;
  int threads = 0;  // 0: the engine's default
  uint64_t seed = 1;
};

[[noreturn]] void usage(const char* argv0, int code) {
  std::fprintf(code == 0 ? stdout : stderr,
               "usage: %s [--epochs N] [--threads N] [--seed N]\n"
               "  trains a small conv1d classifier on synthetic sequences and prints the loss per epoch\n",
               argv0);
  std::exit(code);
}

long long parse_number(const char* argv0, std::string_view flag, const char* text, long long min, long long max) {
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < min || value > max) {
    std::fprintf(stderr, "%s: %.*s needs an integer in [%lld, %lld], got '%s'\n", argv0, static_cast<int>(flag.size()),
                 flag.data(), min, max, text);
    std::exit(2);
  }
  return value;
}

Options parse_args(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") usage(argv[0], 0);
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: unknown or incomplete argument '%s'\n", argv[0], argv[i]);
      usage(argv[0], 2);
    }
    const char* value = argv[++i];
    if (arg == "--epochs") {
      options.epochs = static_cast<int>(parse_number(argv[0], arg, value, 1, 10000));
    } else if (arg == "--threads") {
      options.threads = static_cast<int>(parse_number(argv[0], arg, value, 1, 1024));
    } else if (arg == "--seed") {
      options.seed = static_cast<uint64_t>(parse_number(argv[0], arg, value, 0, INT64_MAX));
    } else {
      std::fprintf(stderr, "%s: unknown argument '%.*s'\n", argv[0], static_cast<int>(arg.size()), arg.data());
      usage(argv[0], 2);
    }
  }
  return options;
}

struct Dataset {
  std::vector<float> x;  // (N, C, T), row-major
  std::vector<int64_t> y;
  int64_t size = 0;
};

// Class 0: slow waves (1.5-3 cycles per sequence), class 1: faster ones (3.5-5).
// Every channel has its own phase and amplitude; Gaussian noise on top.
Dataset make_dataset(int64_t n, std::mt19937_64& rng) {
  Dataset d;
  d.size = n;
  d.x.resize(static_cast<size_t>(n * kChannels * kLength));
  d.y.resize(static_cast<size_t>(n));
  std::uniform_real_distribution<float> phase(0.0F, 2.0F * std::numbers::pi_v<float>);
  std::uniform_real_distribution<float> amplitude(0.5F, 1.5F);
  std::uniform_real_distribution<float> slow(1.5F, 3.0F);
  std::uniform_real_distribution<float> fast(3.5F, 5.0F);
  std::normal_distribution<float> noise(0.0F, 1.2F);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t label = static_cast<int64_t>(rng() % 2);
    d.y[static_cast<size_t>(i)] = label;
    const float cycles = label == 0 ? slow(rng) : fast(rng);
    for (int64_t c = 0; c < kChannels; ++c) {
      const float p = phase(rng);
      const float a = amplitude(rng);
      for (int64_t t = 0; t < kLength; ++t) {
        const float angle = 2.0F * std::numbers::pi_v<float> * cycles * static_cast<float>(t) / kLength + p;
        d.x[static_cast<size_t>((i * kChannels + c) * kLength + t)] = a * std::sin(angle) + noise(rng);
      }
    }
  }
  return d;
}

// PyTorch's default initialisation for conv and linear layers: kaiming-uniform
// with a = sqrt(5), i.e. U(-1/sqrt(fan_in), 1/sqrt(fan_in)), bias likewise.
TensorF uniform_parameter(const motion::Shape& shape, int64_t fan_in, std::mt19937_64& rng) {
  const float bound = 1.0F / std::sqrt(static_cast<float>(fan_in));
  std::uniform_real_distribution<float> u(-bound, bound);
  std::vector<float> values(static_cast<size_t>(motion::shape_numel(shape)));
  for (auto& v : values) v = u(rng);
  TensorF p = TensorF::from_vector(shape, std::move(values));
  p.set_requires_grad(true);
  return p;
}

struct Model {
  TensorF conv_w, conv_b, fc_w, fc_b;

  explicit Model(std::mt19937_64& rng)
      : conv_w(uniform_parameter({kFilters, kChannels, kKernel}, kChannels * kKernel, rng)),
        conv_b(uniform_parameter({kFilters}, kChannels * kKernel, rng)),
        fc_w(uniform_parameter({kClasses, kFilters * kPooled}, kFilters * kPooled, rng)),
        fc_b(uniform_parameter({kClasses}, kFilters * kPooled, rng)) {}

  std::vector<TensorF*> parameters() { return {&conv_w, &conv_b, &fc_w, &fc_b}; }

  TensorF forward(const TensorF& x) const {  // (B, C, T) -> logits (B, classes)
    motion::Conv1dOptions conv;
    conv.padding = kKernel / 2;
    TensorF h = motion::conv1d(x, conv_w, conv);
    h = motion::add(h, motion::reshape(conv_b, {1, kFilters, 1}));
    h = motion::relu(h);
    h = motion::max_pool1d(h, 2, 2);
    h = motion::reshape(h, {x.size(0), kFilters * kPooled});
    return motion::linear(h, fc_w, fc_b);
  }
};

// Adam with PyTorch's defaults and bias correction.
class Adam {
 public:
  Adam(std::vector<TensorF*> params, double lr) : params_(std::move(params)), lr_(static_cast<float>(lr)) {
    for (TensorF* p : params_) {
      m_.emplace_back(static_cast<size_t>(p->numel()), 0.0F);
      v_.emplace_back(static_cast<size_t>(p->numel()), 0.0F);
    }
  }

  void step() {
    motion::NoGradGuard no_grad;
    ++t_;
    const float c1 = 1.0F - std::pow(kBeta1, static_cast<float>(t_));
    const float c2 = 1.0F - std::pow(kBeta2, static_cast<float>(t_));
    for (size_t i = 0; i < params_.size(); ++i) {
      TensorF& p = *params_[i];
      const TensorF g = p.grad();
      if (!g.defined()) continue;
      const float* gd = g.data();
      float* pd = p.data();
      for (int64_t j = 0; j < p.numel(); ++j) {
        float& m = m_[i][static_cast<size_t>(j)];
        float& v = v_[i][static_cast<size_t>(j)];
        m = kBeta1 * m + (1.0F - kBeta1) * gd[j];
        v = kBeta2 * v + (1.0F - kBeta2) * gd[j] * gd[j];
        pd[j] -= lr_ * (m / c1) / (std::sqrt(v / c2) + kEps);
      }
    }
  }

  void zero_grad() {
    for (TensorF* p : params_) p->zero_grad();
  }

 private:
  static constexpr float kBeta1 = 0.9F;
  static constexpr float kBeta2 = 0.999F;
  static constexpr float kEps = 1e-8F;
  std::vector<TensorF*> params_;
  std::vector<std::vector<float>> m_, v_;
  float lr_;
  int64_t t_ = 0;
};

// The samples `order[begin, end)` of d as a (B, C, T) tensor and labels.
TensorF batch_input(const Dataset& d, const std::vector<int64_t>& order, int64_t begin, int64_t end,
                    std::vector<int64_t>& labels) {
  const int64_t per = kChannels * kLength;
  std::vector<float> values(static_cast<size_t>((end - begin) * per));
  labels.clear();
  for (int64_t i = begin; i < end; ++i) {
    const int64_t s = order[static_cast<size_t>(i)];
    std::copy_n(d.x.begin() + s * per, per, values.begin() + (i - begin) * per);
    labels.push_back(d.y[static_cast<size_t>(s)]);
  }
  return TensorF::from_vector({end - begin, kChannels, kLength}, std::move(values));
}

int64_t count_correct(const TensorF& logits, const std::vector<int64_t>& labels) {
  const float* z = logits.data();
  int64_t correct = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    const int64_t predicted = z[i * kClasses + 1] > z[i * kClasses] ? 1 : 0;
    correct += predicted == labels[i] ? 1 : 0;
  }
  return correct;
}

struct Evaluation {
  double loss = 0;
  double accuracy = 0;
};

Evaluation evaluate(const Model& model, const Dataset& d) {
  motion::NoGradGuard no_grad;
  std::vector<int64_t> order(static_cast<size_t>(d.size));
  for (int64_t i = 0; i < d.size; ++i) order[static_cast<size_t>(i)] = i;
  std::vector<int64_t> labels;
  const TensorF logits = model.forward(batch_input(d, order, 0, d.size, labels));
  return {motion::cross_entropy(logits, labels).item(),
          static_cast<double>(count_correct(logits, labels)) / static_cast<double>(d.size)};
}

int run(const Options& options) {
  if (options.threads > 0) motion::set_num_threads(options.threads);
  std::mt19937_64 rng(options.seed);
  const Dataset train = make_dataset(kTrainSize, rng);
  const Dataset test = make_dataset(kTestSize, rng);
  Model model(rng);
  Adam optimizer(model.parameters(), kLearningRate);

  std::printf("motion-demo: conv1d(%lld->%lld, k=%lld) + relu + max_pool1d(2) + linear(%lld->%lld), Adam lr=%g\n",
              static_cast<long long>(kChannels), static_cast<long long>(kFilters), static_cast<long long>(kKernel),
              static_cast<long long>(kFilters * kPooled), static_cast<long long>(kClasses), kLearningRate);
  std::printf("data: %lld train / %lld test sequences of shape (C=%lld, T=%lld), batch %lld, threads %d, seed %llu\n",
              static_cast<long long>(kTrainSize), static_cast<long long>(kTestSize), static_cast<long long>(kChannels),
              static_cast<long long>(kLength), static_cast<long long>(kBatch), motion::num_threads(),
              static_cast<unsigned long long>(options.seed));

  const Evaluation initial = evaluate(model, train);
  std::printf("epoch %3d  train loss %.4f  train acc %5.1f%%  test acc %5.1f%%\n", 0, initial.loss,
              100.0 * initial.accuracy, 100.0 * evaluate(model, test).accuracy);

  const auto start = std::chrono::steady_clock::now();
  std::vector<int64_t> order(static_cast<size_t>(train.size));
  for (int64_t i = 0; i < train.size; ++i) order[static_cast<size_t>(i)] = i;
  std::vector<int64_t> labels;
  Evaluation final_train = initial;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (int64_t begin = 0; begin < train.size; begin += kBatch) {
      const int64_t end = std::min(begin + kBatch, train.size);
      const TensorF x = batch_input(train, order, begin, end, labels);
      const TensorF loss = motion::cross_entropy(model.forward(x), labels);
      motion::backward(loss);
      optimizer.step();
      optimizer.zero_grad();
    }
    final_train = evaluate(model, train);
    std::printf("epoch %3d  train loss %.4f  train acc %5.1f%%  test acc %5.1f%%\n", epoch, final_train.loss,
                100.0 * final_train.accuracy, 100.0 * evaluate(model, test).accuracy);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("trained %d epochs in %.2f s; loss %.4f -> %.4f\n", options.epochs, seconds, initial.loss,
              final_train.loss);
  if (!(final_train.loss < initial.loss)) {
    std::fprintf(stderr, "motion-demo: the loss did not fall (%.4f -> %.4f)\n", initial.loss, final_train.loss);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_args(argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motion-demo: %s\n", e.what());
    return 1;
  }
}
