#include "core/defaults.h"

#include "core/avr_port.h"
#include "core/five_bar_ik.h"

namespace gl {

bool set_standing_zero_angles(RobotConfig& cfg) {
    float front = 0.0f, rear = 0.0f;
    if (five_bar_ik(cfg.leg, cfg.path.x_offset_mm, -cfg.path.stance_height_mm, front, rear) != IkStatus::ok)
        return false;
    for (uint8_t leg = 0; leg < kLegCount; ++leg) {
        cfg.servo[2 * leg].zero_angle_rad = front;
        cfg.servo[2 * leg + 1].zero_angle_rad = rear;
    }
    return true;
}

RobotConfig default_robot_config() {
    RobotConfig cfg;
    default_robot_config(cfg);
    return cfg;
}

namespace {
static_assert(hal::kServoCount == 9, "kDefaults lists nine servos");
constexpr float kDefaultUsPerRad = 2000.0f / 3.14159265f;  // 2000 us per 180 deg = 636.62 us/rad
// centre, direction, scale, zero (the back: flat; the legs' zeros follow below), limits
#define GL_DEFAULT_SERVO \
    { 1500, 1, kDefaultUsPerRad, 0.0f, 600, 2400 }
// In flash, copied in one go: field by field, the float constants cost ~3x their size in code.
const RobotConfig kDefaults GL_FLASH = {
    1,                            // robot_id
    {35.0f, 42.0f, 68.0f, 5.0f},  // axis separation, crank, distal, singularity margin
    {80.0f, 15.0f, 0.0f, 20.0f},  // stance height, swing height, x offset, back amplitude
    {GL_DEFAULT_SERVO, GL_DEFAULT_SERVO, GL_DEFAULT_SERVO, GL_DEFAULT_SERVO, GL_DEFAULT_SERVO, GL_DEFAULT_SERVO,
     GL_DEFAULT_SERVO, GL_DEFAULT_SERVO, GL_DEFAULT_SERVO},
    600.0f,  // max_slew_deg_per_s
};
#undef GL_DEFAULT_SERVO

// robot id; separation, crank, distal (0.01 mm), margin (0.01 deg); stance height, swing height,
// x offset (0.01 mm), back amplitude (0.01 deg); slew limit (deg/s)
const proto::GeometryWire kDefaultGeometry GL_FLASH = {1, 3500, 4200, 6800, 500, 8000, 1500, 0, 2000, 600};
// Every servo's calibration but its index and zero: centre, direction, scale (0.1 us/rad),
// limits. The zeros (0.01 deg): the standing pose's front and rear joint angles, the back flat.
const proto::ServoCalWire kDefaultServo GL_FLASH = {0, 1500, 1, 6366, 0, 600, 2400};
constexpr int16_t kFrontZeroCdeg = -4634;
constexpr int16_t kRearZeroCdeg = -13366;
}  // namespace

// One servo record copied nine times: smaller than a table of all nine.
void default_firmware_config(FirmwareConfig& cfg) {
    flash_copy(&cfg.geometry, &kDefaultGeometry, sizeof cfg.geometry);
    for (uint8_t i = 0; i < hal::kServoCount; ++i) {
        proto::ServoCalWire& c = cfg.servo[i];
        flash_copy(&c, &kDefaultServo, sizeof c);
        c.index = i;
        c.zero_cdeg = i == kBackServo ? int16_t{0}
                      : (i & 1)       ? kRearZeroCdeg
                                      : kFrontZeroCdeg;  // leg i / 2: front 2i, rear 2i + 1
    }
}

void default_robot_config(RobotConfig& cfg) {
    flash_copy(&cfg, &kDefaults, sizeof cfg);
    set_standing_zero_angles(cfg);  // the default standing pose is reachable (checked in tests)
}

}  // namespace gl
