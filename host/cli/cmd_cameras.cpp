// gaitlab cameras: the V4L2 video devices with their formats and controls (exposure, gain...),
// to choose --camera and the exposure for train and track.
#include <cstdio>

#include "command.h"
#include "vision/v4l2_devices.h"

namespace {
gl::cli::CommandRegistrar reg("cameras", [](CLI::App& app) {
    auto* sub = app.add_subcommand("cameras", "List V4L2 cameras with their formats and controls");
    sub->callback([] {
        auto devices = gl::vision::list_v4l2_devices();
        if (devices.empty()) {
            std::printf("no V4L2 cameras found (no /dev/video* device)\n");
            return;
        }
        for (const auto& d : devices) {
            if (!d.error.empty()) {
                std::printf("%s: %s\n", d.path.c_str(), d.error.c_str());
                continue;
            }
            std::printf("%s: %s (%s, bus %s)%s\n", d.path.c_str(), d.card.c_str(), d.driver.c_str(), d.bus_info.c_str(),
                        d.capture ? "" : " - not a capture node");
            for (const auto& f : d.formats) std::printf("    format  %s\n", f.c_str());
            for (const auto& c : d.controls)
                std::printf("    control %-32s %d (min %d, max %d, step %d, default %d)\n", c.name.c_str(), c.value,
                            c.minimum, c.maximum, c.step, c.default_value);
        }
    });
});
}  // namespace
