#include "tools/motion_lab/run_log.h"

#include <sstream>

#include "core/io/utc_time.h"
#include "core/parallel/thread_pool.h"

namespace motion::lab {

std::string run_log_header(const std::string& command, const CLI::App& cmd) {
  std::ostringstream log;
  log << "# motion-lab " << command << "\n# " << now_utc() << ", " << num_threads() << " threads\n# options:";
  for (const auto* opt : cmd.get_options()) {
    if (opt->count() > 0 && opt->get_name() != "--help") log << " " << opt->get_name() << "=" << opt->as<std::string>();
  }
  return log.str();
}

}  // namespace motion::lab
