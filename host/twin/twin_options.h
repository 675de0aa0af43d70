// Everything that defines one physics twin of the paper's robot. Every default is a physical
// number whose source is given in docs/twin.md; all of them can be overridden by the caller.
#pragma once
#include <stdint.h>

#include "core/defaults.h"
#include "core/types.h"
#include "twin/battery.h"
#include "twin/servo_model.h"

namespace gl::twin {

// Axis of the active back hinge between the two body halves. The paper (Fig. 3) says only
// "back curvature"; pitch (sagittal bending, the spine of refs [29], [30]) is the default.
// Positive joint angle (after the back servo's calibration): pitch = hollow back (the hinge is
// the low point, both ends rise); yaw = the rear half swings to the robot's left. The paper
// gives no sign; docs/twin.md explains why hollow-positive (its best active gait walks forward).
enum class BackAxis { pitch, yaw };

// Axis of the torsion-spring shaft each leg hangs on (paper Fig. 2(a), "the passive DOF").
// lateral: the whole leg swings fore-aft; longitudinal: it swings sideways.
enum class ShaftAxis { lateral, longitudinal };

// Body layout (mm). The paper: ~200 mm long, 4 mm Perspex, two halves joined by the back shaft.
struct BodyLayout {
    double half_length_mm = 100.0;  // each half; the back hinge is at their common edge
    double width_mm = 80.0;
    double plate_thickness_mm = 4.0;
    double perspex_density_kg_m3 = 1180.0;
    double leg_x_mm = 70.0;       // leg motor-frame origin, distance from the hinge along x
    double leg_y_mm = 54.0;       // leg plane distance from the centre line
    double leg_z_mm = -14.0;      // motor axes below the plate mid-plane (servos hang under)
    double link_width_mm = 8.0;   // Perspex links 8 mm x 4 mm (capsule radius = width/2)
    double foot_radius_mm = 4.0;  // fabric-covered foot ball
    double led_height_mm = 8.0;   // IR LED above the plate, over the back hinge
};

// Masses (g) not derived from the Perspex volume.
struct MassBudget {
    double electronics_g = 20.0;  // ATmega328P board, INA219 board, wiring (front half)
    double leg_bracket_g = 6.0;   // per leg: the servo bracket on the spring shaft
    double foot_g = 1.0;          // per leg: foot ball + fabric
    double led_g = 1.0;
};

// Foot / floor contact: fabric on fabric (paper section 4: "the surface and the robot's foot
// were covered with fabric").
struct ContactParams {
    double sliding = 0.9;
    double torsional = 0.005;
    double rolling = 0.0001;
    double solref_time_s = 0.005;  // contact stiffness time constant (>= 2 timesteps)
};

struct SpringShaft {
    ShaftAxis axis = ShaftAxis::lateral;
    double stiffness_nm_per_rad = 1.0;  // ~1.4 deg under a 0.3 N horizontal foot force
    double damping_nm_s_per_rad = 0.01;
};

// The servo supply as the INA219 sees it: a source of fixed voltage behind a resistance (the
// tether and connectors) and the INA219's shunt. With TwinOptions.battery the source is that
// pack (battery.h) instead of voltage_v.
struct PowerSupply {
    double voltage_v = 5.0;
    double source_resistance_ohm = 0.15;
    double shunt_ohm = 0.1;  // the INA219 breakout's R100 shunt
};

// Walls around the arena (off by default): four static planes on the arena border, x = 0 /
// length_mm and y = 0 / width_mm, facing inwards, colliding with the robot only. For collisions
// a plane is a half-space: to a robot inside the arena they are walls taller than the robot. The
// sim world (host/simworld) turns them on so a long session cannot walk the robot out of the
// arena. They are invisible to the virtual camera (a clear fence).
struct ArenaWalls {
    bool enabled = false;
    double length_mm = 600.0;  // along x
    double width_mm = 400.0;   // along y
};

struct TwinOptions {
    RobotConfig robot = default_robot_config();  // geometry and servo calibrations
    double payload_g = 0.0;                      // extra mass split over the two halves, near the hinge
    double timestep_s = 0.001;                   // MuJoCo step; step(dt) runs as many as fit in dt
    uint32_t seed = 1;                           // drives `variation` only; variation 0 = deterministic nominal
    double variation = 0.0;                      // relative spread (e.g. 0.05) of foot friction and servo gains
    bool fixed_base = false;                     // body held in the air (tests of the legs alone)
    BackAxis back_axis = BackAxis::pitch;
    BodyLayout body;
    MassBudget mass;
    ContactParams contact;
    SpringShaft shaft;
    PowerSupply supply;
    BatterySpec battery;  // capacity 0 (default): the ideal source of `supply`
    ArenaWalls walls;
    ServoSpec leg_servo = ServoSpec::mg90s();
    ServoSpec back_servo = ServoSpec::vex393_5v();
};

}  // namespace gl::twin
