// Golden reference tensors (PyTorch 1.13, see ../shared/golden/README.md) and
// the comparison helpers the golden tests use.
//
// A golden file is JSON:
//   {"case": "conv1d_1", "note": "...", "attrs": {...},
//    "tensors": {"x": {"shape": [2, 3, 11], "data": [... row-major ...]}, ...}}
//
//   const Golden golden = Golden::load("conv1d_1");
//   const TensorD x = golden.tensor<double>("x");
//   EXPECT_TRUE(all_close(y, golden.tensor<double>("y"), 1e-10, 1e-12));
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/tensor/tensor.h"

namespace motion::test {

// The shared reference folder: $MOTION_SHARED_DIR when set (ctest sets it),
// else the folder configured at build time (MOTION_DEFAULT_SHARED_DIR).
std::string shared_dir();

// <shared_dir>/golden/<name>.json
std::string golden_path(const std::string& name);

// One golden case. Copies are cheap and share the parsed data; load() parses
// each file once per process.
class Golden {
 public:
  // Loads <shared_dir>/golden/<name>.json, e.g. "conv1d_0". Throws
  // std::runtime_error if the file is missing or malformed (a shape that does
  // not match its data, a non-numeric value, ...).
  static Golden load(const std::string& name);

  const std::string& name() const;  // the "case" field
  const std::string& note() const;
  const nlohmann::json& attrs() const;

  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;  // tensor names, sorted

  // Throw std::out_of_range (listing the available keys) for an unknown key.
  const Shape& shape(const std::string& key) const;
  const std::vector<double>& values(const std::string& key) const;  // as stored (float64)

  // The tensor converted to T (float64 values rounded to float for T = float).
  template <typename T>
  Tensor<T> tensor(const std::string& key) const {
    const std::vector<double>& stored = values(key);
    return Tensor<T>::from_vector(shape(key), std::vector<T>(stored.begin(), stored.end()));
  }

  // A tensor of integral values (e.g. class labels stored as floats) as int64.
  // Throws std::runtime_error if a value is not an integer.
  std::vector<int64_t> int_vector(const std::string& key) const;

  struct StoredTensor {
    Shape shape;
    std::vector<double> data;
  };
  struct Data {
    std::string name;
    std::string note;
    nlohmann::json attrs;
    std::map<std::string, StoredTensor> tensors;
  };

 private:
  explicit Golden(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  const StoredTensor& stored(const std::string& key) const;

  std::shared_ptr<const Data> data_;
};

// How far `actual` is from `expected`, element by element.
struct CloseStats {
  double max_abs_error = 0;  // max |a - e| over elements without NaN
  double max_rel_error = 0;  // max |a - e| / |e| over elements without NaN and with e != 0
  double max_abs_expected = 0;
  int64_t worst_index = -1;  // the element with the largest |a - e| / (atol + rtol |e|)
  double worst_ratio = 0;    // that ratio; the tensors are close when it is <= 1
  int64_t mismatches = 0;    // elements with |a - e| > atol + rtol |e| (or a NaN)
  int64_t nan_count = 0;     // elements where actual or expected is NaN
};

// Statistics over equal-shaped tensors (throws std::invalid_argument otherwise).
template <typename T>
CloseStats close_stats(const Tensor<T>& actual, const Tensor<T>& expected, double rtol, double atol);

// NumPy's allclose: same shape and |a - e| <= atol + rtol |e| for every
// element, NaN never close. A failure names the worst element (flat and
// multi-dimensional index, both values), the shapes and the error maxima; a
// success carries the error maxima as its message.
template <typename T>
::testing::AssertionResult all_close(const Tensor<T>& actual, const Tensor<T>& expected, double rtol, double atol);

}  // namespace motion::test
