// The simulated robot board: simavr's ATmega328P at 16 MHz running the real firmware ELF, with
//  - USART0 on a pseudo-terminal (UartPtyBridge),
//  - an INA219 on TWI address 0x40 (the shared register model) whose current follows the servo
//    pulses (ServoLoadModel), switchable present / absent / NACKing at run time,
//  - every servo and tick-pin edge recorded with its cycle (PinRecorder),
//  - EEPROM contents optionally loaded from / saved to a file (survives board restarts),
//  - external and power-on resets on request (the reset flags set as the chip would),
//  - optionally a real Arduino bootloader in the boot section: the reset vector where the high
//    fuse's BOOTRST and BOOTSZ put it, SPM writes into the boot section refused as the Arduino lock
//    bits (0x0F) do, and an external reset each time a program opens the pty (the Uno's DTR
//    auto-reset), so avrdude flashes it as a real board,
//  - optionally a UART that stops answering after N bytes from the host (a board losing power
//    or its cable halfway through a flash),
//  - each EEPROM byte write busy for the chip's 3.4 ms (simavr writes at once: EEPE is held set
//    here), so a long SAVE_CALIBRATION takes its real time.
// The simulation is throttled to real time (or a multiple) so host-side timeouts mean the same
// as on the real board.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ina219_model.h"
#include "ina219_twi_slave.h"
#include "pin_recorder.h"
#include "servo_load_model.h"
#include "uart_pty_bridge.h"

struct avr_t;

namespace gl::hil {

enum class SensorMode { present, absent, nack };
SensorMode parse_sensor_mode(const std::string& s);  // throws on anything else

struct SpmGuard;

struct SimBoardOptions {
    std::string elf;               // application image; optional with a bootloader (blank flash)
    std::string bootloader_hex;    // start in this bootloader (Intel HEX) as a board fused for it
    uint8_t high_fuse = 0xDE;      // with a bootloader: BOOTSZ1:0 + BOOTRST (Uno 0xDE, Nano 0xDA)
    bool auto_reset = false;       // external reset whenever the pty's slave side is opened
    uint64_t uart_stop_after = 0;  // stop answering after this many bytes from the host (0 = never)
    std::string pty_link;          // optional symlink to the pty slave
    std::string edges_path;        // optional edge log
    std::string eeprom_path;       // optional EEPROM image (1024 bytes)
    SensorMode sensor = SensorMode::present;
    double speed = 1.0;         // simulated seconds per wall second; 0 = unthrottled
    bool profile_tick = false;  // count cycles per program word while the tick pin is high
};

class SimBoard {
public:
    explicit SimBoard(const SimBoardOptions& opt);
    ~SimBoard();

    const std::string& pty_path() const { return pty_->slave_path(); }
    // Runs until the time limit (simulated seconds, 0 = none) or until stop() is called;
    // returns false if the core crashed.
    bool run(double seconds, const std::function<void()>& every_ms);
    void stop() { stop_ = true; }

    void reset_external();
    void reset_power_on();
    // Masks the Timer1 compare A interrupt (TIMSK1.OCIE1A): the servo frame and with it the
    // firmware's tick stop, the main loop keeps polling (until the watchdog resets the chip).
    void stop_timer1_tick();
    void set_sensor(SensorMode m);
    void save_eeprom();
    uint64_t cycle() const;
    uint32_t pc() const;
    double sim_seconds() const;
    const PinRecorder& pins() const { return *pins_; }
    PinRecorder& pins() { return *pins_; }
    const emu::Ina219Model& sensor() const { return ina_; }
    const UartPtyBridge& uart() const { return *pty_; }
    // With a bootloader: where the reset vector points, SPM page writes and erases done, and
    // those refused because they aimed at the boot section.
    uint32_t boot_start() const { return boot_start_; }
    uint64_t spm_pages_written() const;
    uint64_t spm_refused() const;
    uint64_t resets() const { return resets_; }
    // Byte-wise CRC-32 of the application flash (0 .. boot start), to compare with an image.
    uint32_t app_flash_crc() const;
    const Ina219TwiSlave& twi() const { return *twi_; }

    // Stack high-water mark from the RAM the firmware paints at boot (gl::avr::kStackPaint):
    // free = bytes between the statics and the deepest stack use that were never touched since
    // the last reset, used = bytes from the top of RAM down to that point.
    struct StackUse {
        int free_bytes;
        int used_bytes;
    };
    StackUse stack_use() const;

    // With SimBoardOptions::profile_tick: cycles spent at each program word address (index =
    // byte address / 2) while the tick-busy pin (PB4) was high, since construction.
    const std::vector<uint64_t>& tick_profile() const { return profile_; }
    // The same while the pin was low (the main loop's polling and the handlers between ticks).
    const std::vector<uint64_t>& outside_tick_profile() const { return outside_profile_; }

private:
    void load_eeprom();
    void load_bootloader();
    static void on_eecr_write(avr_t* avr, uint16_t addr, uint8_t v, void* self);

    SimBoardOptions opt_;
    avr_t* avr_ = nullptr;
    uint32_t static_end_ = 0;  // first RAM address after .data and .bss
    emu::Ina219Model ina_;
    std::unique_ptr<ServoLoadModel> load_;
    std::unique_ptr<Ina219TwiSlave> twi_;
    std::unique_ptr<UartPtyBridge> pty_;
    std::unique_ptr<PinRecorder> pins_;
    bool stop_ = false;
    uint32_t boot_start_ = 0;
    uint64_t resets_ = 0;
    std::unique_ptr<SpmGuard> spm_;
    std::vector<uint64_t> profile_;
    std::vector<uint64_t> outside_profile_;
};

}  // namespace gl::hil
