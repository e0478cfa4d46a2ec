#include "tools/motion_lab/run_log.h"

#include <ctime>
#include <sstream>

#include "core/parallel/thread_pool.h"

namespace motion::lab {

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string run_log_header(const std::string& command, const CLI::App& cmd) {
  std::ostringstream log;
  log << "# motion-lab " << command << "\n# " << now_utc() << ", " << num_threads() << " threads\n# options:";
  for (const auto* opt : cmd.get_options()) {
    if (opt->count() > 0 && opt->get_name() != "--help") log << " " << opt->get_name() << "=" << opt->as<std::string>();
  }
  return log.str();
}

}  // namespace motion::lab
