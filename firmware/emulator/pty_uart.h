// hal::Uart of the emulated board: the MCU's bounded TX and RX rings plus the wire between
// them and the host (a ByteTransport: the pty master or an in-memory pipe).
//
// The wire runs at the configured baud rate in the board's time (8N1: 10 bits per byte), so
// the firmware sees the same back-pressure as on the board: write_space() is the free room in
// a 256-byte TX ring that empties at line rate. Bytes the host cannot take are lost on the
// wire (a real UART never waits).
// Host -> board, the host's bytes enter the RX ring no faster than the line rate (11.52 bytes
// per ms of board time at 115200 baud); the rest wait in the transport, as they wait in the
// host's UART or USB buffer on a real board. A byte that arrives while the RX ring is full (the
// firmware has not read it for the ~22 ms the line takes to fill it) is lost and counted: the
// firmware's take_rx_lost() reports it. A pause between two services longer than
// max_service_gap_us is the host not running the board (a stalled process in real time): the
// board's loop did not run either, so the line time counted for it is capped there.
// baud = 0 means an ideal wire: unlimited rate, nothing lost to RX overruns.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "byte_faults.h"
#include "byte_transport.h"
#include "core/hal.h"

namespace gl::emu {

struct UartOptions {
    size_t tx_capacity = 256;
    size_t rx_capacity = 256;
    uint32_t baud = 115200;
    // The longest pause between two services that counts as line time in full (EmulatedBoard
    // services at least once a tick, 10 ms; at 115200 baud 115 bytes, under the RX ring's 256).
    uint32_t max_service_gap_us = 10000;
    ByteFaultConfig rx_faults;  // host -> board
    ByteFaultConfig tx_faults;  // board -> host
};

struct UartCounters {
    uint64_t tx_bytes = 0;     // put on the wire
    uint64_t tx_lost = 0;      // on the wire but refused by the transport
    uint64_t tx_refused = 0;   // write() calls' bytes that did not fit in the TX ring
    uint64_t rx_bytes = 0;     // delivered into the RX ring
    uint64_t rx_overruns = 0;  // arrived while the RX ring was full (lost)
};

class PtyUart final : public hal::Uart {
public:
    PtyUart(ByteTransport& transport, const UartOptions& options = {});

    size_t read(uint8_t* buf, size_t max) override;
    size_t write(const uint8_t* buf, size_t n) override;
    size_t write_space() const override;
    uint16_t take_rx_lost() override;

    // Moves bytes between the rings and the transport for the line time elapsed up to now.
    void service(uint64_t now_us);
    // A reset of the MCU empties both rings.
    void clear();
    void set_faults(const ByteFaultConfig& rx, const ByteFaultConfig& tx);
    const UartCounters& counters() const { return counters_; }
    const ByteFaults& rx_faults() const { return rx_faults_; }  // host -> board: dropped(), corrupted()
    const ByteFaults& tx_faults() const { return tx_faults_; }  // board -> host
    size_t tx_pending() const { return tx_.size(); }
    size_t rx_pending() const { return rx_.size(); }

private:
    // Fixed-capacity FIFO like the MCU's ring buffers.
    class Ring {
    public:
        explicit Ring(size_t capacity) : buf_(capacity) {}
        size_t size() const { return count_; }
        size_t capacity() const { return buf_.size(); }
        size_t space() const { return buf_.size() - count_; }
        bool push(uint8_t b);
        size_t pop(uint8_t* out, size_t max);
        void clear() { head_ = count_ = 0; }
    private:
        std::vector<uint8_t> buf_;
        size_t head_ = 0;
        size_t count_ = 0;
    };

    size_t budget(double& acc, uint64_t elapsed_us) const;  // whole bytes of line time available
    void settle(double& acc, size_t used) const;            // keeps at most ~1 ms for later

    ByteTransport& transport_;
    UartOptions options_;
    Ring tx_;
    Ring rx_;
    ByteFaults rx_faults_;
    ByteFaults tx_faults_;
    UartCounters counters_;
    uint64_t rx_lost_taken_ = 0;  // counters_.rx_overruns at the last take_rx_lost()
    uint64_t last_us_ = 0;
    bool started_ = false;
    double tx_acc_ = 0.0;
    double rx_acc_ = 0.0;
};

}  // namespace gl::emu
