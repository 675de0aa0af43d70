// What the emulated board's INA219 measures: the current drawn from the servo supply and the
// bus voltage, fed into the register model at every emulator step.
//
// Standalone current model (replace it with set_current_source(), e.g. the physics twin's
// torque-based current):
//   I = idle + sum over powered servos of (hold + k_speed * |angular speed|) + stall per
//       stalled servo, plus Gaussian sensor noise;
//   V_bus = supply - I * internal resistance (the battery/regulator sags under load).
// MG90S figures: ~250 mA running flat out at 600 deg/s, ~650 mA stalled, a few mA holding.
#pragma once
#include <cstdint>
#include <functional>
#include <random>

#include "ina219_model.h"
#include "sim_servos.h"

namespace gl::emu {

struct PowerModelParams {
    float supply_v = 5.0f;
    float internal_ohm = 0.15f;
    float idle_ma = 120.0f;  // MCU, regulator, LED
    float hold_ma_per_servo = 8.0f;
    float ma_per_deg_s = 250.0f / 600.0f;  // per servo, proportional to its angular speed
    float stall_ma_per_servo = 650.0f;
    float noise_ma = 1.0f;  // sigma of the sensor noise on the current
    uint64_t seed = 1;
};

class SimIna219 {
public:
    // Current source override: mA drawn at board time t_us.
    using CurrentSource = std::function<float(uint64_t t_us)>;

    SimIna219(Ina219Model& model, const SimServos& servos, const PowerModelParams& params = {});

    // Computes the truth for time t_us and hands it to the register model.
    void update(uint64_t t_us);
    void set_current_source(CurrentSource source) { source_ = std::move(source); }
    void set_supply_v(float v) { params_.supply_v = v; }

    float last_current_ma() const { return last_ma_; }  // noiseless truth
    float last_bus_v() const { return last_bus_v_; }
    const PowerModelParams& params() const { return params_; }
    float servo_current_ma() const;  // the standalone model's servo term

private:
    Ina219Model& model_;
    const SimServos& servos_;
    PowerModelParams params_;
    CurrentSource source_;
    std::mt19937_64 rng_;
    std::normal_distribution<float> noise_{0.0f, 1.0f};
    float last_ma_ = 0.0f;
    float last_bus_v_ = 0.0f;
};

}  // namespace gl::emu
