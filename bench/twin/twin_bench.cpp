// twin_bench: how fast the physics twin runs, and what it does with the paper's gaits.
// Prints, for each case: MuJoCo steps per second (one core), real-time factor, and the trial's
// figures (distance, path, energy) so changes to the model show up as changed numbers.
// Usage: twin_bench [cycles=7]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/defaults.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "twin/twin.h"

namespace {

// The paper's final gaits (spec §3), percent -> fractions, T in ms; stride 35 mm.
gl::Gait paper_gait(bool active) {
    gl::Gait g{};
    const float a[11] = {79, 58, 56, 13, 30, 13, 43, 20, 52, 8, 50};
    const float p[11] = {95, 61, 46, 31, 42, 11, 0, 26, 96, 0, 0};
    const float* v = active ? a : p;
    g.period_ms = v[0] * 10.0f;
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = v[1 + 2 * i] / 100.0f;
        g.duty[i] = v[2 + 2 * i] / 100.0f;
    }
    g.stride_mm = 35.0f;
    return g;
}

void pulses_at(const gl::Gait& g, const gl::RobotConfig& cfg, float t_ms, uint16_t us[9]) {
    static float angles[9] = {};
    gl::gait_pose(g, cfg, t_ms, 1, angles);
    for (int ch = 0; ch < 9; ++ch) us[ch] = gl::angle_to_pulse_us(cfg.servo[ch], angles[ch]);
}

void run(const char* label, const gl::Gait& g, double payload_g, int cycles) {
    gl::twin::TwinOptions o;
    o.payload_g = payload_g;
    gl::twin::Twin twin(o);
    uint16_t us[9];
    pulses_at(g, o.robot, 0, us);
    twin.set_servo_pulses(us);
    twin.reset_pose(150, 200, 0);
    const auto start = twin.led_pose();
    auto prev = start;
    double path = 0;
    const double trial_s = cycles * g.period_ms / 1000.0;
    const double tick = 0.01;
    const auto t0 = std::chrono::steady_clock::now();
    long ticks = 0;
    while (twin.time_s() < trial_s - 1e-9) {
        pulses_at(g, o.robot, static_cast<float>(twin.time_s() * 1000.0), us);
        twin.set_servo_pulses(us);
        twin.step(tick);
        ++ticks;
        const auto p = twin.led_pose();
        path += std::hypot(p.x_mm - prev.x_mm, p.y_mm - prev.y_mm);
        prev = p;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double steps = trial_s / o.timestep_s;
    const auto end = twin.led_pose();
    std::printf(
        "%-22s payload %5.0f g  %8.0f steps/s  x%5.1f real time | dx %+7.1f mm dy %+6.1f mm "
        "path %6.1f mm heading %+5.1f deg | E %6.2f J  Q %7.1f mA*s  mean I %6.1f mA %s\n",
        label, payload_g, steps / wall, trial_s / wall, end.x_mm - start.x_mm, end.y_mm - start.y_mm, path,
        (end.heading_rad - start.heading_rad) * 180.0 / M_PI, twin.energy_j(), twin.charge_mas(),
        twin.charge_mas() / trial_s, twin.fallen() ? "FALLEN" : "");
}

void stand(double seconds) {
    gl::twin::TwinOptions o;
    gl::twin::Twin twin(o);
    uint16_t us[9];
    for (int ch = 0; ch < 9; ++ch) us[ch] = o.robot.servo[ch].centre_us;
    twin.set_servo_pulses(us);
    twin.reset_pose(300, 200, 0);
    const auto a = twin.led_pose();
    const auto t0 = std::chrono::steady_clock::now();
    twin.step(seconds);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto b = twin.led_pose();
    std::printf(
        "%-22s payload %5.0f g  %8.0f steps/s  x%5.1f real time | drift %.3f mm, LED z %.1f mm, "
        "I %.1f mA, V %.3f V, mass %.1f g\n",
        "standing", 0.0, seconds / o.timestep_s / wall, seconds / wall, std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm),
        b.z_mm, twin.servo_current_ma(), twin.bus_voltage_v(), twin.mass_kg() * 1000);
}

}  // namespace

int main(int argc, char** argv) {
    const int cycles = argc > 1 ? std::atoi(argv[1]) : 7;
    stand(5.0);
    run("active-back (paper)", paper_gait(true), 0, cycles);
    run("active-back (paper)", paper_gait(true), 100, cycles);
    run("passive-back (paper)", paper_gait(false), 0, cycles);
    return 0;
}
