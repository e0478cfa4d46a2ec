#include "tests/support/golden.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace motion::test {
namespace {

#ifndef MOTION_DEFAULT_SHARED_DIR
#define MOTION_DEFAULT_SHARED_DIR "../shared"
#endif

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open golden file " + path);
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

Golden::StoredTensor parse_tensor(const std::string& path, const std::string& key, const nlohmann::json& entry) {
  const auto fail = [&](const std::string& why) {
    return std::runtime_error(path + ": tensor \"" + key + "\": " + why);
  };
  if (!entry.is_object() || !entry.contains("shape") || !entry.contains("data")) {
    throw fail("expected an object with \"shape\" and \"data\"");
  }
  const nlohmann::json& shape_json = entry.at("shape");
  const nlohmann::json& data_json = entry.at("data");
  if (!shape_json.is_array()) throw fail("\"shape\" is not an array");
  if (!data_json.is_array()) throw fail("\"data\" is not an array");
  Golden::StoredTensor tensor;
  tensor.shape.reserve(shape_json.size());
  for (const nlohmann::json& d : shape_json) {
    if (!d.is_number_integer() || d.get<int64_t>() < 0) throw fail("bad dimension " + d.dump());
    tensor.shape.push_back(d.get<int64_t>());
  }
  const int64_t numel = shape_numel(tensor.shape);
  if (static_cast<int64_t>(data_json.size()) != numel) {
    throw fail("shape " + shape_to_string(tensor.shape) + " needs " + std::to_string(numel) + " values, data has " +
               std::to_string(data_json.size()));
  }
  tensor.data.reserve(data_json.size());
  for (const nlohmann::json& v : data_json) {
    if (!v.is_number()) throw fail("non-numeric value " + v.dump());
    tensor.data.push_back(v.get<double>());
  }
  return tensor;
}

std::shared_ptr<const Golden::Data> parse_golden(const std::string& path) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (!root.is_object() || !root.contains("tensors") || !root.at("tensors").is_object()) {
    throw std::runtime_error(path + ": expected an object with a \"tensors\" object");
  }
  auto data = std::make_shared<Golden::Data>();
  data->name = root.value("case", std::string());
  data->note = root.value("note", std::string());
  data->attrs = root.contains("attrs") ? root.at("attrs") : nlohmann::json::object();
  for (const auto& [key, entry] : root.at("tensors").items()) {
    data->tensors.emplace(key, parse_tensor(path, key, entry));
  }
  return data;
}

std::string index_to_string(int64_t flat, const Shape& shape) {
  std::vector<int64_t> index(shape.size());
  for (std::size_t d = shape.size(); d-- > 0;) {
    index[d] = shape[d] > 0 ? flat % shape[d] : 0;
    flat = shape[d] > 0 ? flat / shape[d] : 0;
  }
  return shape_to_string(index);
}

}  // namespace

std::string shared_dir() {
  const char* from_env = std::getenv("MOTION_SHARED_DIR");
  if (from_env != nullptr && from_env[0] != '\0') return from_env;
  return MOTION_DEFAULT_SHARED_DIR;
}

std::string golden_path(const std::string& name) { return shared_dir() + "/golden/" + name + ".json"; }

Golden Golden::load(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Data>> cache;
  const std::string path = golden_path(name);
  std::lock_guard<std::mutex> lock(mutex);
  auto found = cache.find(path);
  if (found == cache.end()) found = cache.emplace(path, parse_golden(path)).first;
  return Golden(found->second);
}

const std::string& Golden::name() const { return data_->name; }
const std::string& Golden::note() const { return data_->note; }
const nlohmann::json& Golden::attrs() const { return data_->attrs; }

bool Golden::has(const std::string& key) const { return data_->tensors.count(key) > 0; }

std::vector<std::string> Golden::keys() const {
  std::vector<std::string> names;
  names.reserve(data_->tensors.size());
  for (const auto& entry : data_->tensors) names.push_back(entry.first);
  return names;
}

const Golden::StoredTensor& Golden::stored(const std::string& key) const {
  auto found = data_->tensors.find(key);
  if (found == data_->tensors.end()) {
    std::string available;
    for (const auto& entry : data_->tensors) available += (available.empty() ? "" : ", ") + entry.first;
    throw std::out_of_range("golden " + data_->name + " has no tensor \"" + key + "\" (it has: " + available + ")");
  }
  return found->second;
}

const Shape& Golden::shape(const std::string& key) const { return stored(key).shape; }
const std::vector<double>& Golden::values(const std::string& key) const { return stored(key).data; }

std::vector<int64_t> Golden::int_vector(const std::string& key) const {
  const std::vector<double>& stored_values = values(key);
  std::vector<int64_t> result;
  result.reserve(stored_values.size());
  for (double v : stored_values) {
    const double rounded = std::round(v);
    if (!std::isfinite(v) || rounded != v) {
      throw std::runtime_error("golden " + data_->name + ": tensor \"" + key + "\" holds the non-integer " +
                               std::to_string(v));
    }
    result.push_back(static_cast<int64_t>(rounded));
  }
  return result;
}

template <typename T>
CloseStats close_stats(const Tensor<T>& actual, const Tensor<T>& expected, double rtol, double atol) {
  if (actual.shape() != expected.shape()) {
    throw std::invalid_argument("close_stats: shapes " + shape_to_string(actual.shape()) + " and " +
                                shape_to_string(expected.shape()) + " differ");
  }
  CloseStats stats;
  const T* a = actual.data();
  const T* e = expected.data();
  for (int64_t i = 0; i < actual.numel(); ++i) {
    const double av = static_cast<double>(a[i]);
    const double ev = static_cast<double>(e[i]);
    const double error = std::abs(av - ev);
    const double bound = atol + rtol * std::abs(ev);
    // NaN anywhere is never close, and counts as infinitely far.
    const double ratio = std::isnan(error) ? std::numeric_limits<double>::infinity()
                         : bound > 0       ? error / bound
                         : error > 0       ? std::numeric_limits<double>::infinity()
                                           : 0.0;
    if (std::isnan(error) || error > bound) ++stats.mismatches;
    if (stats.worst_index < 0 || ratio > stats.worst_ratio) {
      stats.worst_index = i;
      stats.worst_ratio = ratio;
    }
    if (std::isnan(error)) {
      stats.nan_count++;
      continue;
    }
    stats.max_abs_error = std::max(stats.max_abs_error, error);
    if (ev != 0) stats.max_rel_error = std::max(stats.max_rel_error, error / std::abs(ev));
    stats.max_abs_expected = std::max(stats.max_abs_expected, std::abs(ev));
  }
  return stats;
}

template <typename T>
::testing::AssertionResult all_close(const Tensor<T>& actual, const Tensor<T>& expected, double rtol, double atol) {
  if (!actual.defined() || !expected.defined()) {
    return ::testing::AssertionFailure() << (actual.defined() ? "expected" : "actual") << " tensor is undefined";
  }
  if (actual.shape() != expected.shape()) {
    return ::testing::AssertionFailure() << "shape " << shape_to_string(actual.shape()) << " differs from expected "
                                         << shape_to_string(expected.shape());
  }
  const CloseStats stats = close_stats(actual, expected, rtol, atol);
  std::ostringstream summary;
  summary.precision(17);
  summary << "shape " << shape_to_string(actual.shape()) << ", max |a - e| = " << stats.max_abs_error
          << ", max |a - e| / |e| = " << stats.max_rel_error << ", max |e| = " << stats.max_abs_expected << " (rtol "
          << rtol << ", atol " << atol << ")";
  if (stats.nan_count > 0) summary << ", " << stats.nan_count << " NaN";
  if (stats.mismatches == 0) return ::testing::AssertionSuccess() << summary.str();
  const int64_t i = stats.worst_index;
  std::ostringstream worst;
  worst.precision(17);
  worst << stats.mismatches << " of " << actual.numel() << " elements differ; worst at flat index " << i << " "
        << index_to_string(i, actual.shape()) << ": actual " << static_cast<double>(actual.data()[i]) << ", expected "
        << static_cast<double>(expected.data()[i])
        << ", |a - e| = " << std::abs(static_cast<double>(actual.data()[i]) - static_cast<double>(expected.data()[i]))
        << " > tolerance " << atol + rtol * std::abs(static_cast<double>(expected.data()[i])) << "; ";
  return ::testing::AssertionFailure() << worst.str() << summary.str();
}

template CloseStats close_stats(const TensorF&, const TensorF&, double, double);
template CloseStats close_stats(const TensorD&, const TensorD&, double, double);
template ::testing::AssertionResult all_close(const TensorF&, const TensorF&, double, double);
template ::testing::AssertionResult all_close(const TensorD&, const TensorD&, double, double);

}  // namespace motion::test
