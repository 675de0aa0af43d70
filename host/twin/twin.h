// The physics twin of the paper's robot: a MuJoCo model (model_builder.h) driven the way the
// real robot is driven - by nine servo pulse widths - and measured the way the real robot is
// measured - an LED seen from above, and the servo supply's current and voltage.
//
// Typical loop (one firmware tick per iteration):
//   gl::twin::Twin twin(opts);
//   twin.set_servo_pulses(start_pulses);          // hold the start pose ...
//   twin.reset_pose(100, 200, 0);                 // ... place the robot, let it settle, t = 0
//   while (twin.time_s() < trial_s) {
//       twin.set_servo_pulses(firmware_outputs);  // from the emulated firmware's ServoOutputs
//       twin.step(0.01);                          // one 100 Hz tick
//       ina219.set(twin.servo_current_ma(), twin.bus_voltage_v());
//       camera.see(twin.led_pose());
//   }
// Nothing here knows about gaits: the twin only sees pulses.
#pragma once
#include <stdint.h>

#include <array>
#include <memory>
#include <string>

#include "twin/twin_options.h"

struct mjModel_;
struct mjData_;

namespace gl::twin {

// Arena frame: mm, origin at a corner of the 600 x 400 mm arena, x along the 600 mm side,
// y along the 400 mm side, z up. Heading: direction of the front half's +x, radians from +x
// counter-clockwise (seen from above, as the overhead camera sees it).
struct LedPose {
    double x_mm, y_mm, z_mm;
    double heading_rad;
};

struct FootState {
    double x_mm, y_mm, z_mm;    // foot centre, arena frame
    double leg_x_mm, leg_y_mm;  // foot centre in the leg's motor frame (x forward, y up), the IK frame
    double closure_gap_mm;      // distance between the two distal tips (0 = loop closed)
    bool contact;               // touching the floor
};
using FootPositions = std::array<FootState, 4>;  // leg order LH, LF, RH, RF

class Twin {
public:
    explicit Twin(const TwinOptions& options = {});
    ~Twin();
    Twin(const Twin&) = delete;
    Twin& operator=(const Twin&) = delete;

    // Pulse widths in servo channel order (hal::kServoCount = 9). 0 = no pulses: that servo goes
    // limp. Other widths are clamped to the servo's own range and mapped through the channel's
    // calibration to a joint target. Takes effect at the next physics step.
    void set_servo_pulses(const uint16_t us[9]);
    void set_servo_pulse(int channel, uint16_t us);
    uint16_t servo_pulse(int channel) const;

    // Advances the physics by dt (as many MuJoCo steps as fit; the remainder carries over, so
    // many small steps stay in phase with the firmware clock).
    void step(double dt_s);
    double time_s() const;

    // Puts the robot at (x, y) with the given heading, its legs in the pose the current pulses
    // command (the standing reference pose for limp channels), feet just above the floor; then
    // lets it settle for settle_s with the pulses held, and restarts time and energy at 0.
    void reset_pose(double x_mm, double y_mm, double heading_rad, double settle_s = 0.5);

    LedPose led_pose() const;
    FootPositions feet() const;
    // Tilt of either body half beyond 50 degrees from upright.
    bool fallen() const;

    // Servo supply (INA219 side). Currents of the last physics step.
    double servo_current_ma(int channel) const;
    double servo_current_ma() const;  // total of the nine
    double bus_voltage_v() const;     // INA219 bus voltage (load side of the shunt)
    double shunt_voltage_mv() const;  // INA219 shunt voltage
    double power_mw() const;          // bus voltage x total current
    // Integrated since the last reset_pose, every physics step (the exact figures; the
    // firmware's own sampled integration should come close to them).
    double energy_j() const;
    double charge_mas() const;

    // The battery (TwinOptions.battery): its state of charge, the charge drawn since the last
    // swap, and its terminal voltage (before the tether and the shunt: what a board powered
    // from the pack sees). Without a battery: soc 1, 0 mAh, the supply's voltage_v.
    double battery_soc() const;
    double battery_used_mah() const;
    double battery_voltage_v() const;
    void swap_battery();  // a fresh pack (BatterySpec.initial_soc)

    // Faults. A jammed servo's gear train is seized: the joint is held at the angle it had when
    // it jammed (put back there, at rest, before every physics step) while the servo's position
    // loop keeps driving its motor against it, so it draws up to its stall current. Stays jammed
    // through reset_pose until jam_servo(channel, false).
    void jam_servo(int channel, bool jammed);
    bool servo_jammed(int channel) const;
    // A horizontal push on the body: impulse_ns (N s) spread evenly over duration_s, towards
    // direction_rad (arena frame, from +x counter-clockwise), applied half to each body half at
    // the height of the LED (above the centres of mass, so it tips the robot as well as
    // shoving it). reset_pose cancels a push still under way.
    void push(double impulse_ns, double direction_rad, double duration_s = 0.05);

    // Joint angles (rad, leg frame / back convention of twin_options.h) and the torques the
    // servos apply, in channel order.
    std::array<double, 9> joint_angles_rad() const;
    std::array<double, 9> joint_targets_rad() const;
    std::array<double, 9> servo_torques_nm() const;

    const TwinOptions& options() const;
    const std::string& mjcf() const;
    double mass_kg() const;         // total mass of the compiled model
    const mjModel_* model() const;  // for viewers / the virtual camera; do not modify
    const mjData_* data() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gl::twin
