#include "sim_system.h"

namespace gl::emu {

bool SimSystem::watchdog_expired(uint64_t now_us) {
    if (kicked_since_check_) {
        last_kick_us_ = now_us;
        kicked_since_check_ = false;
    }
    return timeout_us_ != 0 && now_us - last_kick_us_ >= timeout_us_;
}

}  // namespace gl::emu
