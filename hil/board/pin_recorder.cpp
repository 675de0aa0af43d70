#include "pin_recorder.h"

#include <avr_ioport.h>
#include <sim_avr.h>
#include <sim_io.h>
#include <sim_irq.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gl::hil {

PinRecorder::PinRecorder(avr_t* avr, const std::string& path, std::function<void(int, double, uint64_t)> on_pulse)
    : avr_(avr), on_pulse_(std::move(on_pulse)) {
    if (!path.empty()) {
        file_ = std::fopen(path.c_str(), "w");
        if (!file_) throw std::runtime_error("cannot write edge file " + path + ": " + std::strerror(errno));
        std::fprintf(file_, "# gaitlab-hil edges f_cpu=%u\n", avr->frequency);
    }
    level_.fill(0);
    // The pin map of firmware/targets/atmega328p/pins.h.
    const struct {
        char port;
        int bit;
    } pins[10] = {{'D', 2}, {'D', 3}, {'D', 4}, {'D', 5}, {'D', 6}, {'D', 7}, {'B', 0}, {'B', 1}, {'B', 2}, {'B', 4}};
    for (int ch = 0; ch < 10; ++ch) {
        hooks_[ch] = {this, ch};
        avr_irq_t* irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(pins[ch].port), pins[ch].bit);
        avr_irq_register_notify(irq, &PinRecorder::on_pin, &hooks_[ch]);
    }
}

PinRecorder::~PinRecorder() {
    if (file_) std::fclose(file_);
}

void PinRecorder::flush() {
    if (file_) std::fflush(file_);
}

void PinRecorder::on_pin(avr_irq_t*, uint32_t value, void* hook) {
    auto* h = static_cast<Hook*>(hook);
    h->self->edge(h->channel, value != 0);
}

void PinRecorder::edge(int channel, bool level) {
    if (level_[channel] == (level ? 1 : 0)) return;  // simavr also reports unchanged writes
    level_[channel] = level ? 1 : 0;
    const uint64_t now = avr_->cycle;
    ++edges_;
    if (file_) std::fprintf(file_, "%llu %d %d\n", static_cast<unsigned long long>(now), channel, level ? 1 : 0);
    if (level) {
        rise_[channel] = now;
        return;
    }
    if (rise_[channel] == 0) return;
    const uint64_t cycles = now - rise_[channel];
    if (channel == kTickChannel) {
        ++ticks_.count;
        ticks_.sum_cycles += cycles;
        if (cycles > ticks_.max_cycles) ticks_.max_cycles = cycles;
    } else if (on_pulse_) {
        on_pulse_(channel, double(cycles) * 1e6 / double(avr_->frequency), now);
    }
}

}  // namespace gl::hil
