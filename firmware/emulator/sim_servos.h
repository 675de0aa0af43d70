// hal::ServoOutputs of the emulated board: records every channel's commanded pulse and models
// the shaft of an MG90S micro servo behind it.
//
// Model: pulse 500..2500 us maps linearly onto 0..180 deg (pulses outside are clamped to the
// mechanical range); the shaft moves toward the commanded angle at most at the servo's slew
// rate (MG90S no-load: 0.1 s per 60 deg = 600 deg/s), so it lags the command; a width of 0
// (no pulses) leaves the servo limp: the shaft stays where it is and draws no current. A
// blocked shaft (test hook: a leg pressed against something) does not move while powered:
// that is a stall. Not modelled: the 50 Hz frame delay, the deadband, inertia/overshoot.
#pragma once
#include <array>
#include <cstdint>
#include <functional>

#include "core/hal.h"

namespace gl::emu {

struct ServoModelParams {
    uint16_t min_pulse_us = 500;   // pulse at 0 deg
    uint16_t max_pulse_us = 2500;  // pulse at range_deg
    float range_deg = 180.0f;
    float max_speed_deg_s = 600.0f;   // 60 deg / 0.1 s
    float initial_angle_deg = 90.0f;  // where a shaft rests at power-on
};

struct ServoState {
    uint16_t commanded_us = 0;  // last pulse width written; 0 = limp
    float target_deg = 0.0f;    // angle the command asks for
    float angle_deg = 0.0f;     // actual shaft angle
    float speed_deg_s = 0.0f;   // signed angular speed over the last step
    bool blocked = false;
    bool powered() const { return commanded_us != 0; }
    bool stalled() const;  // powered, blocked and not at its target
};

class SimServos final : public hal::ServoOutputs {
public:
    static constexpr uint8_t kChannels = hal::kServoCount;
    using History = std::function<void(uint64_t t_us, const std::array<ServoState, kChannels>&)>;
    using CommandHook = std::function<void(uint64_t t_us, uint8_t channel, uint16_t width_us)>;

    explicit SimServos(const ServoModelParams& params = {});

    void set_pulse_us(uint8_t channel, uint16_t width_us) override;  // out-of-range channel: ignored, counted

    // Advances every shaft to time now_us (the first call only sets the time origin).
    void advance(uint64_t now_us);
    // Power-on / MCU reset: outputs off; shafts stay where they are.
    void all_limp();

    const ServoState& state(uint8_t channel) const { return states_.at(channel); }
    const std::array<ServoState, kChannels>& states() const { return states_; }
    uint16_t commanded_us(uint8_t ch) const { return state(ch).commanded_us; }
    float angle_deg(uint8_t ch) const { return state(ch).angle_deg; }
    float speed_deg_s(uint8_t ch) const { return state(ch).speed_deg_s; }
    void set_blocked(uint8_t channel, bool blocked) { states_.at(channel).blocked = blocked; }
    float pulse_to_deg(uint16_t width_us) const;
    const ServoModelParams& params() const { return params_; }
    uint64_t commands() const { return commands_; }
    uint64_t bad_channel_commands() const { return bad_channel_; }

    void on_history(History h) { history_ = std::move(h); }
    void on_command(CommandHook h) { command_hook_ = std::move(h); }

private:
    ServoModelParams params_;
    std::array<ServoState, kChannels> states_{};
    uint64_t now_us_ = 0;
    bool started_ = false;
    uint64_t commands_ = 0;
    uint64_t bad_channel_ = 0;
    History history_;
    CommandHook command_hook_;
};

}  // namespace gl::emu
