// Random, stratified and leave-participants-out splits and majority
// down-sampling over index lists; see splits.h (report chapters 5.3, 5.5).
#include "core/mocap/dataset/splits.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "core/random/random.h"

namespace motion {
namespace {

void check_indices(const std::vector<std::size_t>& indices, std::size_t n, const char* what) {
  std::set<std::size_t> seen;
  for (std::size_t i : indices) {
    if (i >= n)
      throw std::out_of_range(std::string(what) + ": index " + std::to_string(i) + " of " + std::to_string(n) +
                              " labels");
    if (!seen.insert(i).second)
      throw std::invalid_argument(std::string(what) + ": index " + std::to_string(i) + " repeats");
  }
}

void check_unique(const std::vector<std::size_t>& indices, const char* what) {
  check_indices(indices, static_cast<std::size_t>(-1), what);
}

Split sorted(Split s) {
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.validation.begin(), s.validation.end());
  return s;
}

// Groups `indices` by labels[i], keeping index order inside a group.
std::map<std::string, std::vector<std::size_t>> by_class(const std::vector<std::string>& labels,
                                                         const std::vector<std::size_t>& indices) {
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i : indices) groups[labels[i]].push_back(i);
  return groups;
}

}  // namespace

std::size_t study_validation_size(Task task) {
  switch (task) {
    case Task::kWeight:
      return 50;
    case Task::kBalance:
    case Task::kStrategy:
      break;
  }
  return 100;
}

const std::vector<std::string>& task_classes(Task task) {
  static const std::vector<std::string> weight = {"heavy", "heaviest"};
  static const std::vector<std::string> balance = {"balanced", "unbalanced"};
  static const std::vector<std::string> strategy = {"A", "B", "C", "D", "G"};
  switch (task) {
    case Task::kWeight:
      return weight;
    case Task::kBalance:
      return balance;
    case Task::kStrategy:
      break;
  }
  return strategy;
}

std::string task_label(Task task, const TrialLabels& labels) {
  const int c = task_class_index(task, labels);
  return c < 0 ? std::string() : task_classes(task)[static_cast<std::size_t>(c)];
}

int task_class_index(Task task, const TrialLabels& labels) {
  const std::string& value = task == Task::kWeight    ? labels.weight
                             : task == Task::kBalance ? labels.balance
                                                      : labels.strategy;
  const auto& classes = task_classes(task);
  for (std::size_t c = 0; c < classes.size(); ++c)
    if (classes[c] == value) return static_cast<int>(c);
  return -1;
}

std::vector<std::size_t> task_indices(Task task, const std::vector<TrialLabels>& labels) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (task_class_index(task, labels[i]) >= 0) out.push_back(i);
  return out;
}

Split random_validation_split(const std::vector<std::size_t>& indices, std::size_t validation_size, uint64_t seed) {
  check_unique(indices, "random_validation_split");
  if (validation_size > indices.size())
    throw std::invalid_argument("random_validation_split: " + std::to_string(validation_size) +
                                " validation trials requested from " + std::to_string(indices.size()));
  std::vector<std::size_t> order = indices;
  std::sort(order.begin(), order.end());  // the result depends on the set, not on its order
  Rng rng(seed);
  portable_shuffle(order, rng);
  Split s;
  s.validation.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(validation_size));
  s.train.assign(order.begin() + static_cast<std::ptrdiff_t>(validation_size), order.end());
  return sorted(std::move(s));
}

Split stratified_validation_split(const std::vector<std::string>& labels, const std::vector<std::size_t>& indices,
                                  std::size_t validation_size, uint64_t seed) {
  check_indices(indices, labels.size(), "stratified_validation_split");
  if (validation_size > indices.size())
    throw std::invalid_argument("stratified_validation_split: " + std::to_string(validation_size) +
                                " validation trials requested from " + std::to_string(indices.size()));
  const auto groups = by_class(labels, indices);
  // Largest-remainder allocation of validation_size over the classes.
  std::vector<std::size_t> take;
  std::vector<std::pair<double, std::size_t>> remainders;  // (fraction, class position)
  std::size_t allocated = 0, pos = 0;
  for (const auto& [label, members] : groups) {
    const double exact = static_cast<double>(validation_size) * static_cast<double>(members.size()) /
                         static_cast<double>(indices.size());
    const auto whole = static_cast<std::size_t>(exact);
    take.push_back(whole);
    allocated += whole;
    remainders.emplace_back(exact - static_cast<double>(whole), pos++);
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t r = 0; allocated < validation_size; ++r, ++allocated)
    ++take[remainders[r % remainders.size()].second];

  Split s;
  std::size_t c = 0;
  for (const auto& [label, members] : groups) {
    std::vector<std::size_t> order = members;
    std::sort(order.begin(), order.end());
    Rng rng(derive_seed(seed, c));
    portable_shuffle(order, rng);
    const auto k = static_cast<std::ptrdiff_t>(take[c]);
    s.validation.insert(s.validation.end(), order.begin(), order.begin() + k);
    s.train.insert(s.train.end(), order.begin() + k, order.end());
    ++c;
  }
  return sorted(std::move(s));
}

Split leave_participants_out(const std::vector<std::string>& participants, const std::vector<std::size_t>& indices,
                             const std::vector<std::string>& held_out) {
  check_indices(indices, participants.size(), "leave_participants_out");
  const std::set<std::string> out(held_out.begin(), held_out.end());
  std::set<std::string> found;
  Split s;
  for (std::size_t i : indices) {
    if (out.count(participants[i])) {
      s.validation.push_back(i);
      found.insert(participants[i]);
    } else {
      s.train.push_back(i);
    }
  }
  for (const std::string& p : out)
    if (!found.count(p)) throw std::invalid_argument("leave_participants_out: participant '" + p + "' has no trial");
  return sorted(std::move(s));
}

Split leave_participants_out(const std::vector<std::string>& participants, const std::vector<std::size_t>& indices,
                             std::size_t k, uint64_t seed, std::vector<std::string>* chosen) {
  check_indices(indices, participants.size(), "leave_participants_out");
  std::set<std::string> unique;
  for (std::size_t i : indices) unique.insert(participants[i]);
  if (k > unique.size())
    throw std::invalid_argument("leave_participants_out: " + std::to_string(k) + " participants requested, " +
                                std::to_string(unique.size()) + " available");
  std::vector<std::string> pool(unique.begin(), unique.end());  // sorted
  Rng rng(seed);
  portable_shuffle(pool, rng);
  pool.resize(k);
  std::sort(pool.begin(), pool.end());
  if (chosen) *chosen = pool;
  return leave_participants_out(participants, indices, pool);
}

std::vector<std::size_t> downsample_majority(const std::vector<std::string>& labels,
                                             const std::vector<std::size_t>& indices, uint64_t seed) {
  check_indices(indices, labels.size(), "downsample_majority");
  const auto groups = by_class(labels, indices);
  if (groups.empty()) return {};
  std::size_t smallest = indices.size();
  for (const auto& [label, members] : groups) smallest = std::min(smallest, members.size());
  std::vector<std::size_t> kept;
  std::size_t c = 0;
  for (const auto& [label, members] : groups) {
    std::vector<std::size_t> order = members;
    std::sort(order.begin(), order.end());
    if (order.size() > smallest) {
      Rng rng(derive_seed(seed, c));
      portable_shuffle(order, rng);
      order.resize(smallest);
    }
    kept.insert(kept.end(), order.begin(), order.end());
    ++c;
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

Split study_split(Task task, const std::vector<TrialLabels>& labels, uint64_t seed) {
  std::vector<std::size_t> idx = task_indices(task, labels);
  std::vector<std::string> names(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) names[i] = task_label(task, labels[i]);
  if (task == Task::kWeight) {
    idx = downsample_majority(names, idx, derive_seed(seed, 1000));
    return stratified_validation_split(names, idx, study_validation_size(task), derive_seed(seed, 1001));
  }
  return random_validation_split(idx, study_validation_size(task), derive_seed(seed, 1001));
}

}  // namespace motion
