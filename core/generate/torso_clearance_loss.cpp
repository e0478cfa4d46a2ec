#include "core/generate/torso_clearance_loss.h"

#include <stdexcept>
#include <vector>

#include "core/eval/strict_plausibility.h"
#include "core/eval/torso_box.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {
namespace {

constexpr int kLsho = 5, kRsho = 6, kLasi = 7, kRasi = 8, kLpsi = 9, kRpsi = 10;
constexpr int kLhnd = 11, kRhnd = 12, kBowl = 15;
constexpr double kMetresToCm = 100.0;

struct ClearedPoint {
  int marker;
  double margin;
};
constexpr ClearedPoint kPoints[] = {
    {kLhnd, kHandClearanceM}, {kRhnd, kHandClearanceM}, {kBowl, kBowlBallRadius + kBowlClearanceM}};

// The generated motions in metres, (B, T, 48) row-major, without a graph.
class MotionMetres {
 public:
  template <typename T>
  MotionMetres(const Tensor<T>& motions, const FeatureNormalization& n)
      : frames_(motions.size(1)), values_(static_cast<std::size_t>(motions.numel())) {
    for (std::size_t i = 0; i < values_.size(); ++i) {
      const std::size_t column = i % kFeatureCount;
      values_[i] = static_cast<double>(motions.data()[i]) * n.stddev()[column] + n.mean()[column];
    }
  }
  // Marker m of motion b at frame f, or w of the way to frame f + 1.
  Eigen::Vector3d at(int64_t b, int64_t f, int m, double w) const {
    const Eigen::Vector3d a = point(b, f, m);
    return w == 0 ? a : Eigen::Vector3d((1 - w) * a + w * point(b, f + 1, m));
  }

 private:
  Eigen::Vector3d point(int64_t b, int64_t f, int m) const {
    const double* p = values_.data() + ((b * frames_ + f) * kFeatureCount + 3 * m);
    return {p[0], p[1], p[2]};
  }
  int64_t frames_;
  std::vector<double> values_;
};

// The constant faces of one point at one substep: per instant (B, count, 1)
// the outward normal's three components and n . p0 + d0 (zero outside).
template <typename T>
struct FaceConstants {
  Tensor<T> normal[3], offset;
};

template <typename T>
FaceConstants<T> face_constants(const MotionMetres& m, int64_t batch, int64_t count, double w,
                                const ClearedPoint& point) {
  FaceConstants<T> c;
  for (auto& n : c.normal) n = Tensor<T>::zeros({batch, count, 1});
  c.offset = Tensor<T>::zeros({batch, count, 1});
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t f = 0; f < count; ++f) {
      const TorsoBox box = torso_box(TorsoMarkers{m.at(b, f, kLsho, w), m.at(b, f, kRsho, w), m.at(b, f, kLasi, w),
                                                  m.at(b, f, kRasi, w), m.at(b, f, kLpsi, w), m.at(b, f, kRpsi, w)});
      const Eigen::Vector3d p = m.at(b, f, point.marker, w);
      const TorsoExit e = box.exit(p, point.margin);
      if (!(e.depth > 0)) continue;
      const int64_t i = b * count + f;
      for (int a = 0; a < 3; ++a) c.normal[a].data()[i] = static_cast<T>(e.normal[a]);
      c.offset.data()[i] = static_cast<T>(e.normal.dot(p) + e.depth);
    }
  }
  return c;
}

// Axis a of marker m in metres, at `count` instants w of the way from frame f to f + 1: (B, count, 1).
template <typename T>
Tensor<T> instants(const Tensor<T>& motions, const FeatureNormalization& n, int m, int a, int64_t count, double w) {
  const auto column = static_cast<std::size_t>(3 * m + a);
  const Tensor<T> x = slice(motions, 2, static_cast<int64_t>(column), 1);
  Tensor<T> at = slice(x, 1, 0, count);
  if (w != 0) at = add(mul_scalar(at, static_cast<T>(1 - w)), mul_scalar(slice(x, 1, 1, count), static_cast<T>(w)));
  return add_scalar(mul_scalar(at, static_cast<T>(n.stddev()[column])), static_cast<T>(n.mean()[column]));
}

}  // namespace

template <typename T>
Tensor<T> torso_clearance_loss(const Tensor<T>& motions, const FeatureNormalization& normalization) {
  if (motions.dim() != 3 || motions.size(2) != kFeatureCount || motions.size(1) < 2) {
    throw std::invalid_argument("torso_clearance_loss: motions must be (B, T >= 2, 48)");
  }
  if (normalization.features() != kFeatureCount) {
    throw std::invalid_argument("torso_clearance_loss: the normalisation must have 48 features");
  }
  const int64_t batch = motions.size(0), frames = motions.size(1);
  const MotionMetres metres(motions, normalization);
  Tensor<T> total;
  for (int s = 0; s < kSubsteps; ++s) {
    const double w = static_cast<double>(s) / kSubsteps;
    const int64_t count = s == 0 ? frames : frames - 1;
    for (const ClearedPoint& point : kPoints) {
      const FaceConstants<T> c = face_constants<T>(metres, batch, count, w, point);
      Tensor<T> along = mul_constant(instants(motions, normalization, point.marker, 0, count, w), c.normal[0]);
      for (int a = 1; a < 3; ++a) {
        along = add(along, mul_constant(instants(motions, normalization, point.marker, a, count, w), c.normal[a]));
      }
      const Tensor<T> term = sum(square(sub(c.offset, along)));
      total = total.defined() ? add(total, term) : term;
    }
  }
  return mul_scalar(total, static_cast<T>(kMetresToCm * kMetresToCm / static_cast<double>(batch)));
}

template TensorF torso_clearance_loss(const TensorF&, const FeatureNormalization&);
template TensorD torso_clearance_loss(const TensorD&, const FeatureNormalization&);

}  // namespace motion
