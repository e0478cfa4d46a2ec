// MetricChildren: the children of a prometheus-cpp family by their label
// values, found again without building a label set. Family::Add builds its
// Labels map and a new metric (a histogram's buckets included) on every call
// before it finds the existing child; a request's metrics do that several
// times per call. Here the first call of a label combination adds the child,
// later calls look it up by the values (no allocation). Thread-safe; the
// children are never removed (their families only grow).
#pragma once

#include <prometheus/family.h>

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace motion::server {

template <class Metric>
class MetricChildren {
 public:
  // label_names: the labels that vary, in the order get() gives their values;
  // fixed: labels every child has.
  MetricChildren(prometheus::Family<Metric>& family, std::vector<std::string> label_names,
                 prometheus::Labels fixed = {})
      : family_(family), names_(std::move(label_names)), fixed_(std::move(fixed)) {}

  // The child with these label values (added with args, e.g. a histogram's buckets, the first time).
  template <class... Args>
  Metric& get(std::initializer_list<std::string_view> values, const Args&... args) {
    if (values.size() != names_.size()) throw std::invalid_argument("MetricChildren: one value per label");
    std::lock_guard lock(mutex_);
    const auto it = children_.find(values);
    if (it != children_.end()) return *it->second;
    prometheus::Labels labels = fixed_;
    std::size_t i = 0;
    for (std::string_view v : values) labels[names_[i++]] = std::string(v);
    Metric& child = family_.Add(labels, args...);
    children_.emplace(std::vector<std::string>(values.begin(), values.end()), &child);
    return child;
  }

 private:
  // Orders label values, stored (strings) or looked up (views), lexicographically.
  struct ValuesLess {
    using is_transparent = void;
    template <class A, class B>
    bool operator()(const A& a, const B& b) const {
      return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
        return std::string_view(x) < std::string_view(y);
      });
    }
  };

  prometheus::Family<Metric>& family_;
  const std::vector<std::string> names_;
  const prometheus::Labels fixed_;
  std::mutex mutex_;
  std::map<std::vector<std::string>, Metric*, ValuesLess> children_;
};

}  // namespace motion::server
