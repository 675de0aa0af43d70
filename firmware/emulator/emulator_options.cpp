#include "emulator_options.h"

#include <stdexcept>

namespace gl::emu {

hal::ResetCause parse_reset_cause(const std::string& text) {
    if (text == "power_on") return hal::ResetCause::power_on;
    if (text == "external") return hal::ResetCause::external;
    if (text == "brown_out") return hal::ResetCause::brown_out;
    if (text == "watchdog") return hal::ResetCause::watchdog;
    if (text == "software") return hal::ResetCause::software;
    throw std::invalid_argument("reset cause '" + text +
                                "' is not one of power_on, external, brown_out, watchdog, software");
}

const char* reset_cause_name(hal::ResetCause cause) {
    switch (cause) {
    case hal::ResetCause::power_on: return "power_on";
    case hal::ResetCause::external: return "external";
    case hal::ResetCause::brown_out: return "brown_out";
    case hal::ResetCause::watchdog: return "watchdog";
    case hal::ResetCause::software: return "software";
    case hal::ResetCause::unknown: break;
    }
    return "unknown";
}

}  // namespace gl::emu
