// One emulated gaitlab board: the real firmware core on host implementations of every HAL
// interface (ArduPilot SITL style). Used by the gaitlab-emu program (over a pty) and embedded
// in-process by the physics twin and the trainer (over a MemoryTransport, in stepped time).
//
// Stepped clock: advance_us() runs the main loop every poll_interval_us and every tick() that
// falls due (every kTicksPerServoFrame-th one starting a servo frame, as on the board), in
// virtual time, as fast as the host can. Realtime clock: run_realtime() does the
// same against the wall clock until told to stop.
//
// Threads: the board is not locked. While run_realtime() runs on one thread, other threads talk
// to it only through a MemoryTransport (which is thread-safe) and read nothing else.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>

#include "emulator_options.h"
#include "file_storage.h"
#include "firmware_instance.h"
#include "ina219_model.h"
#include "memory_transport.h"
#include "pty_uart.h"
#include "sim_clock.h"
#include "sim_i2c.h"
#include "sim_ina219.h"
#include "sim_servos.h"
#include "sim_system.h"

namespace gl::emu {

class EmulatedBoard {
public:
    // transport: where the UART's wire goes; null = an in-memory pipe (see host_link()).
    // firmware: what runs on the board; empty = the real firmware core.
    explicit EmulatedBoard(const EmulatorOptions& options, std::shared_ptr<ByteTransport> transport = nullptr,
                           FirmwareFactory firmware = {});
    ~EmulatedBoard();
    EmulatedBoard(const EmulatedBoard&) = delete;
    EmulatedBoard& operator=(const EmulatedBoard&) = delete;

    // Powers the board up (begin() with the configured reset cause). advance_us and
    // run_realtime boot implicitly; call it yourself to see what begin() did before any time
    // passes.
    void boot();
    // Stepped clock only: runs the board for dt microseconds of board time.
    void advance_us(uint64_t dt);
    // Realtime clock only: runs until stop becomes true.
    void run_realtime(const std::atomic<bool>& stop);
    // Resets the MCU: outputs off, UART rings emptied, firmware rebuilt, begin() again. On a
    // board without power it is the power coming back (with that cause).
    void reset(hal::ResetCause cause);
    // The board loses its supply: the firmware stops, the outputs go off, the UART rings are
    // emptied. advance_us then only moves the clock, the servo shafts, the sensor and the wire
    // (bytes from the host are lost) until reset() powers it up again.
    void power_off();
    bool powered() const { return powered_; }

    uint64_t now_us() const { return clock_.now_us(); }
    bool booted() const { return fw_ != nullptr; }
    uint64_t ticks() const { return ticks_; }
    uint64_t polls() const { return polls_; }
    uint64_t resets() const { return resets_; }          // after the first boot
    uint64_t late_ticks() const { return late_ticks_; }  // realtime: ticks dropped to catch up

    // The running gl::Firmware (state(), config(), servo_pulse_us()...); null before boot or
    // when the board runs another program.
    const Firmware* firmware() const { return fw_ ? fw_->real() : nullptr; }
    const hal::Board& board() const { return board_; }
    SimClock& clock() { return clock_; }
    PtyUart& uart() { return uart_; }
    SimI2c& i2c() { return i2c_; }
    SimServos& servos() { return servos_; }
    SimIna219& ina219() { return ina219_; }
    Ina219Model& ina219_model() { return ina219_model_; }
    FileStorage& storage() { return storage_; }
    SimSystem& system() { return system_; }
    ByteTransport& transport() { return *transport_; }
    // The host end of the in-memory wire; null when the board was given another transport.
    MemoryTransport* host_link() { return memory_link_; }
    const EmulatorOptions& options() const { return options_; }

private:
    // Brings every simulated part to board time now_us and moves UART bytes.
    void update_devices(uint64_t now_us);
    // One pass of the main loop at the current time: devices, poll, due tick, watchdog.
    void loop_once(uint64_t now_us);

    EmulatorOptions options_;
    std::shared_ptr<ByteTransport> transport_;
    MemoryTransport* memory_link_ = nullptr;
    FirmwareFactory factory_;
    SimClock clock_;
    PtyUart uart_;
    SimI2c i2c_;
    Ina219Model ina219_model_;
    SimServos servos_;
    SimIna219 ina219_;
    FileStorage storage_;
    SimSystem system_;
    hal::Board board_;
    std::unique_ptr<FirmwareInstance> fw_;
    uint64_t next_tick_us_ = 0;
    uint64_t ticks_ = 0;
    uint64_t polls_ = 0;
    uint64_t resets_ = 0;
    uint64_t late_ticks_ = 0;
    bool powered_ = true;
};

}  // namespace gl::emu
