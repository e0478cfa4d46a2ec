// Independent pieces of work (say, the critic's passes over real, fake and
// interpolated motions) spread over the engine's threads, each piece whole on
// one thread.
#pragma once

#include <functional>
#include <vector>

namespace motion {

// Runs every task once and returns when all have finished. The tasks are
// dealt to the threads in contiguous runs (as parallel_for deals indices), so
// which thread runs which task depends only on the task and thread counts.
// Inside a task the ops run serially on its thread, with the caller's grad
// mode. With one thread the tasks run in order on the caller. An exception
// from a task is rethrown here once all have finished.
void run_concurrently(const std::vector<std::function<void()>>& tasks);

}  // namespace motion
