// Named points at which a crash test can kill the process, in the manner of
// FreeBSD's fail(9) and etcd's gofail: the fault scripts
// (scripts/fault-publish-kill.sh) set
//   MOTION_FAULT_POINT=<name>[:N]
// in a process's environment, and the N-th time (default the first) that
// process reaches fault_point(<name>) it sends itself SIGKILL, so the kill
// lands exactly between two steps of a publish. Without the variable a fault
// point does nothing but read the environment.
//
// The points (see docs/reliability.md, item 10):
//   publish.staging-created     the staging folder exists, empty
//   publish.checkpoint-written  model.ckpt is complete in the staging folder
//   publish.files-written       the files beside it (training.log, ...) too
//   publish.ready-to-rename     the before-rename step (e.g. the gate's labels) has run
//   publish.renamed             the version folder is in place
//   atomic-file.synced          a temporary file is written and fsync'ed, not yet renamed over its target
#pragma once

#include <string_view>

namespace motion {

// The names above; an unknown name in MOTION_FAULT_POINT never fires, a
// malformed value is reported on stderr and never fires.
void fault_point(std::string_view name);

// MOTION_FAULT_POINT parsed: the point's name and the hit that fires (>= 1).
// Throws std::invalid_argument for a malformed value ("name:0", "name:x").
// The name views `value`.
struct FaultPointSetting {
  std::string_view name;
  long hit = 1;
};
FaultPointSetting parse_fault_point_setting(std::string_view value);

}  // namespace motion
