// Records every edge of the servo pins (D2..D10, channels 0..8) and of the tick-busy pin (D12,
// channel 9) with its exact CPU cycle, to a text file:
//     # gaitlab-hil edges f_cpu=16000000
//     <cycle> <channel> <level>
// and keeps what the board model needs live: the latest pulse width per channel (for the servo
// load model) and the tick cost statistics (cycles between the tick pin's rise and fall).
#pragma once
#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

struct avr_t;
struct avr_irq_t;

namespace gl::hil {

constexpr int kServoChannels = 9;
constexpr int kTickChannel = 9;

struct TickStats {
    uint64_t count = 0;
    uint64_t max_cycles = 0;
    uint64_t sum_cycles = 0;
    double mean_cycles() const { return count ? double(sum_cycles) / double(count) : 0.0; }
};

class PinRecorder {
public:
    // path may be empty (no file, statistics only). on_pulse(channel, width_us, cycle) is called
    // at every falling servo edge.
    PinRecorder(avr_t* avr, const std::string& path, std::function<void(int, double, uint64_t)> on_pulse);
    ~PinRecorder();
    PinRecorder(const PinRecorder&) = delete;
    PinRecorder& operator=(const PinRecorder&) = delete;

    const TickStats& tick_stats() const { return ticks_; }
    void reset_tick_stats() { ticks_ = {}; }
    uint64_t edges() const { return edges_; }
    void flush();

private:
    struct Hook {
        PinRecorder* self;
        int channel;
    };
    static void on_pin(avr_irq_t*, uint32_t value, void* hook);
    void edge(int channel, bool level);

    avr_t* avr_;
    std::FILE* file_ = nullptr;
    std::function<void(int, double, uint64_t)> on_pulse_;
    std::array<Hook, 10> hooks_{};
    std::array<int8_t, 10> level_{};
    std::array<uint64_t, 10> rise_{};
    TickStats ticks_;
    uint64_t edges_ = 0;
};

}  // namespace gl::hil
