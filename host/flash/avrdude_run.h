// Runs avrdude (or any program) without a shell, feeding its stdout + stderr to an AvrdudeLog
// and to `echo` as it arrives, and stops it (SIGTERM, then SIGKILL after 2 s) when the log
// shows no progress for stall_s seconds or the run passes total_s seconds.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "flash/avrdude_log.h"

namespace gl::flash {

struct RunLimits {
    double stall_s = 30;   // no progress (sync attempt, handshake, percent of write or verify)
    double total_s = 180;  // the whole run
};

RunEnd run_avrdude(const std::vector<std::string>& argv, const RunLimits& limits, AvrdudeLog& log,
                   const std::function<void(std::string_view)>& echo = {});

}  // namespace gl::flash
