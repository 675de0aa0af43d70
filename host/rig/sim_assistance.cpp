#include "rig/sim_assistance.h"

#include <sstream>

#include "simworld/sim_world.h"
#include "trainer/plain_number.h"

namespace gl::rig {

void SimAssistance::rescue(const std::string& reason) {
    const auto& o = world_.options();
    world_.reset_robot(o.start_x_mm, o.start_y_mm, o.start_heading_rad, "rescue: " + reason);
    // The carry happens before the loop's next step; let the robot stand a moment.
    world_.wait_until(world_.time_s() + 0.3);
}

std::vector<trainer::Intervention> SimAssistance::take_interventions() {
    using trainer::plain_number;
    std::vector<trainer::Intervention> out;
    for (const auto& c : world_.take_interventions()) {
        std::ostringstream d;
        d << "{\"by\":\"sim experimenter\",\"sim_time_s\":" << plain_number(c.t_s) << ",\"from\":["
          << plain_number(c.from_x_mm, 4) << "," << plain_number(c.from_y_mm, 4) << ","
          << plain_number(c.from_heading_rad, 3) << "],\"to\":[" << plain_number(c.to_x_mm, 4) << ","
          << plain_number(c.to_y_mm, 4) << "," << plain_number(c.to_heading_rad, 3) << "]}";
        out.push_back({c.reason, d.str()});
    }
    return out;
}

}  // namespace gl::rig
