#include "pty_uart.h"

#include <algorithm>

namespace gl::emu {

bool PtyUart::Ring::push(uint8_t b) {
    if (count_ == buf_.size()) return false;
    buf_[(head_ + count_) % buf_.size()] = b;
    ++count_;
    return true;
}

size_t PtyUart::Ring::pop(uint8_t* out, size_t max) {
    const size_t n = std::min(max, count_);
    for (size_t i = 0; i < n; ++i) {
        out[i] = buf_[head_];
        head_ = (head_ + 1) % buf_.size();
    }
    count_ -= n;
    return n;
}

PtyUart::PtyUart(ByteTransport& transport, const UartOptions& options)
    : transport_(transport),
      options_(options),
      tx_(options.tx_capacity),
      rx_(options.rx_capacity),
      rx_faults_(options.rx_faults),
      tx_faults_(options.tx_faults) {}

size_t PtyUart::read(uint8_t* buf, size_t max) { return rx_.pop(buf, max); }

size_t PtyUart::write(const uint8_t* buf, size_t n) {
    size_t k = 0;
    while (k < n && tx_.push(buf[k])) ++k;
    counters_.tx_refused += n - k;
    return k;
}

size_t PtyUart::write_space() const { return tx_.space(); }

uint16_t PtyUart::take_rx_lost() {
    const uint64_t n = counters_.rx_overruns - rx_lost_taken_;
    rx_lost_taken_ = counters_.rx_overruns;
    return static_cast<uint16_t>(std::min<uint64_t>(n, 0xFFFF));
}

void PtyUart::clear() {
    tx_.clear();
    rx_.clear();
    rx_lost_taken_ = counters_.rx_overruns;  // a new firmware starts with nothing lost
}

void PtyUart::set_faults(const ByteFaultConfig& rx, const ByteFaultConfig& tx) {
    rx_faults_.configure(rx);
    tx_faults_.configure(tx);
}

size_t PtyUart::budget(double& acc, uint64_t elapsed_us) const {
    acc += options_.baud / 10.0 / 1e6 * static_cast<double>(elapsed_us);
    return static_cast<size_t>(acc);
}

void PtyUart::settle(double& acc, size_t used) const {
    // Line time not used now is gone, except about 1 ms of it: a byte written just after a
    // service call would have gone out during that time on a real, idle UART.
    const double carry = std::max(1.0, options_.baud / 10.0 / 1e3);
    acc = std::min(acc - static_cast<double>(used), carry);
}

void PtyUart::service(uint64_t now_us) {
    const uint64_t elapsed = started_ ? std::min<uint64_t>(now_us - last_us_, options_.max_service_gap_us) : 0;
    started_ = true;
    last_us_ = now_us;
    const bool ideal = options_.baud == 0;

    // Board -> host.
    // What does not fit in this slice of line time waits in the ring for the next one.
    size_t tx_n = ideal ? tx_.size() : std::min(tx_.size(), budget(tx_acc_, elapsed));
    if (!ideal) settle(tx_acc_, tx_n);
    uint8_t chunk[256];
    while (tx_n > 0) {
        const size_t n = tx_.pop(chunk, std::min(tx_n, sizeof chunk));
        tx_n -= n;
        size_t kept = 0;
        for (size_t i = 0; i < n; ++i)
            if (tx_faults_.pass(chunk[i])) chunk[kept++] = chunk[i];
        counters_.tx_bytes += n;
        const size_t taken = transport_.write_some(chunk, kept);
        counters_.tx_lost += kept - taken;
    }

    // After the bytes went out, so that a transport draining for an absent listener leaves
    // nothing behind for the next one.
    transport_.service();

    // Host -> board.
    size_t rx_n = ideal ? rx_.space() : budget(rx_acc_, elapsed);
    size_t rx_used = 0;
    while (rx_n > 0) {
        const size_t n = transport_.read_some(chunk, std::min(rx_n, sizeof chunk));
        if (n == 0) break;
        rx_n -= n;
        rx_used += n;
        for (size_t i = 0; i < n; ++i) {
            uint8_t b = chunk[i];
            if (!rx_faults_.pass(b)) continue;
            if (rx_.push(b)) ++counters_.rx_bytes;
            else ++counters_.rx_overruns;
        }
    }
    if (!ideal) settle(rx_acc_, rx_used);
}

}  // namespace gl::emu
