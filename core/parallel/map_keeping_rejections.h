// One preparation per input, in parallel over the worker threads, keeping
// the inputs it rejects with their reasons: the corpus loops of training
// (classifier_run.h, wgan_trainer.h), where one bad trial must not stop the
// others and the user is told which trials were left out and why.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/parallel/thread_pool.h"

namespace motion {

template <class Out>
struct KeptAndRejected {
  std::vector<Out> kept;              // in input order
  std::vector<std::string> rejected;  // "<id>: <reason>", in input order
};

// Calls make(inputs[i]) for every i (one input per parallel_for item, so
// the result does not depend on the thread count); a std::exception thrown
// by make rejects that input as "<input.id>: <what()>". `progress(done,
// total)` is called once per input, one call at a time.
template <class Out, class In, class Make>
KeptAndRejected<Out> map_keeping_rejections(const std::vector<In>& inputs, const Make& make,
                                            const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  std::vector<std::optional<Out>> made(inputs.size());
  std::vector<std::string> errors(inputs.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  parallel_for(static_cast<int64_t>(inputs.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const auto k = static_cast<std::size_t>(i);
      try {
        made[k].emplace(make(inputs[k]));
      } catch (const std::exception& e) {
        errors[k] = inputs[k].id + ": " + e.what();
      }
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress(++done, inputs.size());
      }
    }
  });
  KeptAndRejected<Out> out;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (made[k]) {
      out.kept.push_back(std::move(*made[k]));
    } else {
      out.rejected.push_back(std::move(errors[k]));
    }
  }
  return out;
}

}  // namespace motion
