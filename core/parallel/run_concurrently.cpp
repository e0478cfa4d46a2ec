#include "core/parallel/run_concurrently.h"

#include "core/autograd/grad_mode.h"
#include "core/parallel/thread_pool.h"

namespace motion {

void run_concurrently(const std::vector<std::function<void()>>& tasks) {
  const bool grad_mode = GradMode::enabled();
  parallel_for(static_cast<int64_t>(tasks.size()), 1, [&](int64_t begin, int64_t end) {
    const GradModeGuard mode(grad_mode);
    for (int64_t i = begin; i < end; ++i) tasks[static_cast<std::size_t>(i)]();
  });
}

}  // namespace motion
