// What the servos draw from the supply, from the pulses the firmware sends them, so the INA219
// reading follows the servo commands: a board baseline, a holding current per driven servo and
// a moving current proportional to how fast its command changes (MG90S: ~250 mA at its no-load
// speed of ~0.1 s per 60 deg, i.e. ~7400 us of pulse width per second).
#pragma once
#include <array>
#include <cstdint>

namespace gl::hil {

struct ServoLoadParams {
    double board_ma = 60.0;    // MCU + regulator + sensor
    double hold_ma = 12.0;     // per servo receiving pulses
    double moving_ma = 250.0;  // at full speed
    double full_speed_us_per_s = 7400.0;
    double supply_v = 5.0;
    double supply_ohm = 0.15;  // battery + wiring: the bus sags under load
};

class ServoLoadModel {
public:
    explicit ServoLoadModel(uint32_t f_cpu, ServoLoadParams p = {}) : f_cpu_(f_cpu), p_(p) {}
    // A pulse of width_us ended on channel at cycle.
    void pulse(int channel, double width_us, uint64_t cycle);
    // Supply current (mA) and bus voltage (V) at cycle: servos without a pulse for 50 ms are limp.
    double current_ma(uint64_t cycle) const;
    double bus_v(uint64_t cycle) const { return p_.supply_v - p_.supply_ohm * current_ma(cycle) / 1000.0; }

private:
    struct Channel {
        uint64_t last_cycle = 0;
        double width_us = 0.0;
        double speed_us_per_s = 0.0;
    };
    uint32_t f_cpu_;
    ServoLoadParams p_;
    std::array<Channel, 9> ch_{};
};

}  // namespace gl::hil
