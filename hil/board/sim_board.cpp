#include "sim_board.h"

#include <avr_eeprom.h>
#include <avr_flash.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_cycle_timers.h>

#include <unistd.h>

#include <boost/crc.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "flash/boards.h"
#include "flash/intel_hex.h"

namespace gl::hil {

// An I/O module registered after the core's own, so simavr asks it first about each SPM: it
// refuses page erases and writes aimed at the boot section (the Arduino lock bits 0x0F: BLB1
// mode 3, SPM may not write the boot section) and counts the page writes it lets through.
struct SpmGuard {
    avr_io_t io{};  // first member: simavr hands the handler &io
    uint32_t boot_start = 0;
    uint64_t written = 0, refused = 0;
};

namespace {
constexpr uint32_t kFcpu = 16000000;
constexpr uint16_t kEepromSize = 1024;
constexpr uint32_t kFlashBytes = 32768;
constexpr uint16_t kSpmcsr = 0x57;  // data-space address of SPMCSR
constexpr uint8_t kSelfprgen = 0x01, kPgers = 0x02, kPgwrt = 0x04;

int spm_guard_ioctl(avr_io_t* io, uint32_t ctl, void*) {
    if (ctl != AVR_IOCTL_FLASH_SPM) return -1;
    auto* g = reinterpret_cast<SpmGuard*>(io);
    avr_t* avr = io->avr;
    const uint8_t spmcsr = avr->data[kSpmcsr];
    if (!(spmcsr & kSelfprgen) || !(spmcsr & (kPgers | kPgwrt))) return -1;  // buffer fill, RWW enable
    const uint32_t z = avr->data[30] | uint32_t(avr->data[31]) << 8;
    if (z >= g->boot_start) {
        avr->data[kSpmcsr] = uint8_t(spmcsr & ~kSelfprgen);
        ++g->refused;
        return 0;
    }
    if (spmcsr & kPgwrt) ++g->written;
    return -1;  // the flash module does the erase or write
}

// ATmega328P registers (data addresses) and bits the board reaches into.
constexpr uint16_t kEecr = 0x3F;
constexpr uint8_t kEepe = 1u << 1, kEempe = 1u << 2;
constexpr uint16_t kTimsk1 = 0x6F;
constexpr uint8_t kOcie1a = 1u << 1;
// Erase and write of one EEPROM byte (datasheet: 3.4 ms).
constexpr avr_cycle_count_t kEepromWriteCycles = kFcpu / 1000000 * 3400;

avr_cycle_count_t eeprom_write_done(avr_t* avr, avr_cycle_count_t, void*) {
    avr->data[kEecr] = static_cast<uint8_t>(avr->data[kEecr] & ~kEepe);
    return 0;
}
}  // namespace

SensorMode parse_sensor_mode(const std::string& s) {
    if (s == "present") return SensorMode::present;
    if (s == "absent") return SensorMode::absent;
    if (s == "nack") return SensorMode::nack;
    throw std::invalid_argument("INA219 mode '" + s + "' is not one of present, absent, nack");
}

SimBoard::SimBoard(const SimBoardOptions& opt) : opt_(opt) {
    if (opt.elf.empty() && opt.bootloader_hex.empty())
        throw std::invalid_argument("the board needs a firmware ELF or a bootloader");
    elf_firmware_t fw{};
    if (!opt.elf.empty()) {
        // simavr's loader chats on stdout, which carries our own protocol: send it to stderr.
        std::fflush(stdout);
        const int saved_stdout = dup(STDOUT_FILENO);
        dup2(STDERR_FILENO, STDOUT_FILENO);
        const int rc = elf_read_firmware(opt.elf.c_str(), &fw);
        std::fflush(stdout);
        dup2(saved_stdout, STDOUT_FILENO);
        close(saved_stdout);
        if (rc != 0) throw std::runtime_error("cannot read firmware ELF " + opt.elf);
    }
    avr_ = avr_make_mcu_by_name("atmega328p");
    if (!avr_) throw std::runtime_error("simavr has no atmega328p core");
    avr_init(avr_);
    avr_->frequency = kFcpu;
    if (!opt.elf.empty()) {
        avr_load_firmware(avr_, &fw);
        static_end_ = 0x100 + fw.datasize + fw.bsssize;
    }
    avr_->log = LOG_WARNING;
    if (!opt.bootloader_hex.empty()) load_bootloader();

    load_ = std::make_unique<ServoLoadModel>(kFcpu);
    twi_ = std::make_unique<Ina219TwiSlave>(avr_, ina_);
    pty_ = std::make_unique<UartPtyBridge>(avr_, opt.pty_link, opt.auto_reset, opt.uart_stop_after);
    if (opt.auto_reset) pty_->on_open([this] { reset_external(); });
    pins_ = std::make_unique<PinRecorder>(avr_, opt.edges_path, [this](int ch, double w, uint64_t cyc) {
        load_->pulse(ch, w, cyc);
        ina_.set_truth(float(load_->current_ma(cyc)), float(load_->bus_v(cyc)));
    });
    set_sensor(opt.sensor);
    ina_.set_truth(float(load_->current_ma(0)), float(load_->bus_v(0)));
    if (!opt.eeprom_path.empty()) load_eeprom();
    // After simavr's own EECR handler (which stores the byte and clears EEPE at once): both run.
    avr_register_io_write(avr_, kEecr, &SimBoard::on_eecr_write, this);
}

// A write of EEMPE | EEPE (the second of the two sbi of a byte write, EEMPE still set): simavr
// has stored the byte; EEPE stays set for the chip's write time, which the firmware's next
// EEPROM access waits out, as on the chip.
void SimBoard::on_eecr_write(avr_t* avr, uint16_t, uint8_t v, void*) {
    if ((v & (kEepe | kEempe)) != (kEepe | kEempe)) return;
    avr->data[kEecr] = static_cast<uint8_t>(avr->data[kEecr] | kEepe);
    avr_cycle_timer_cancel(avr, eeprom_write_done, nullptr);
    avr_cycle_timer_register(avr, kEepromWriteCycles, eeprom_write_done, nullptr);
}

void SimBoard::stop_timer1_tick() { avr_->data[kTimsk1] = static_cast<uint8_t>(avr_->data[kTimsk1] & ~kOcie1a); }

SimBoard::~SimBoard() {
    // A destructor must not throw: a failed save is reported, and the board still shuts down.
    try {
        if (!opt_.eeprom_path.empty()) save_eeprom();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sim board: %s\n", e.what());
    }
    pins_.reset();
    pty_.reset();
    twi_.reset();
    if (avr_) avr_terminate(avr_);
    spm_.reset();  // after avr_terminate: simavr keeps a pointer to it until then
}

void SimBoard::load_bootloader() {
    const gl::flash::HexImage img = gl::flash::read_intel_hex(opt_.bootloader_hex);
    boot_start_ = kFlashBytes - gl::flash::boot_section_bytes(opt_.high_fuse);
    if (img.chunks.empty()) throw std::runtime_error("bootloader " + opt_.bootloader_hex + " has no data");
    if (img.chunks.front().address < boot_start_ || img.end() > kFlashBytes) {
        char why[160];
        std::snprintf(why, sizeof why,
                      "bootloader spans 0x%04X-0x%04X, outside the boot section 0x%04X-0x7FFF of high fuse 0x%02X",
                      img.chunks.front().address, img.end() - 1, boot_start_, opt_.high_fuse);
        throw std::runtime_error(opt_.bootloader_hex + ": " + why);
    }
    for (const auto& c : img.chunks) std::copy(c.bytes.begin(), c.bytes.end(), avr_->flash + c.address);
    avr_->codeend = avr_->flashend;
    avr_->fuse[1] = opt_.high_fuse;
    avr_->lockbits = 0x0F;
    avr_->reset_pc = gl::flash::boot_reset(opt_.high_fuse) ? boot_start_ : 0;
    spm_ = std::make_unique<SpmGuard>();
    spm_->io.kind = "spm-guard";
    spm_->io.ioctl = spm_guard_ioctl;
    spm_->boot_start = boot_start_;
    avr_register_io(avr_, &spm_->io);
    reset_power_on();
}

uint64_t SimBoard::spm_pages_written() const { return spm_ ? spm_->written : 0; }
uint64_t SimBoard::spm_refused() const { return spm_ ? spm_->refused : 0; }

uint32_t SimBoard::app_flash_crc() const {
    boost::crc_32_type crc;
    crc.process_bytes(avr_->flash, boot_start_ ? boot_start_ : kFlashBytes);
    return crc.checksum();
}

void SimBoard::load_eeprom() {
    std::ifstream in(opt_.eeprom_path, std::ios::binary);
    if (!in) return;  // first run: the chip's EEPROM starts blank (0xFF)
    std::vector<uint8_t> buf(kEepromSize, 0xFF);
    in.read(reinterpret_cast<char*>(buf.data()), kEepromSize);
    avr_eeprom_desc_t d{buf.data(), 0, kEepromSize};
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &d);
}

void SimBoard::save_eeprom() {
    if (opt_.eeprom_path.empty()) return;
    avr_eeprom_desc_t d{nullptr, 0, kEepromSize};
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &d);
    if (!d.ee) return;
    std::ofstream out(opt_.eeprom_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(d.ee), kEepromSize);
    if (!out) throw std::runtime_error("cannot write EEPROM image " + opt_.eeprom_path);
}

void SimBoard::set_sensor(SensorMode m) {
    ina_.set_present(m != SensorMode::absent);
    ina_.set_nack(m == SensorMode::nack);
}

void SimBoard::reset_external() {
    ++resets_;
    avr_reset(avr_);
    avr_regbit_clear(avr_, avr_->reset_flags.porf);
    avr_regbit_set(avr_, avr_->reset_flags.extrf);
}

void SimBoard::reset_power_on() {
    ++resets_;
    avr_reset(avr_);
    avr_regbit_set(avr_, avr_->reset_flags.porf);
}

SimBoard::StackUse SimBoard::stack_use() const {
    constexpr uint8_t kPaint = 0xC5;  // gl::avr::kStackPaint (firmware/targets/atmega328p/system.h)
    uint32_t a = static_end_;
    // .noinit (a few bytes) sits between .bss and the painted area.
    for (int skip = 0; skip < 8 && a <= avr_->ramend && avr_->data[a] != kPaint; ++skip) ++a;
    const uint32_t start = a;
    while (a <= avr_->ramend && avr_->data[a] == kPaint) ++a;
    return StackUse{int(a - start), int(avr_->ramend + 1 - a)};
}

uint64_t SimBoard::cycle() const { return avr_->cycle; }
uint32_t SimBoard::pc() const { return avr_->pc; }
double SimBoard::sim_seconds() const { return double(avr_->cycle) / double(kFcpu); }

bool SimBoard::run(double seconds, const std::function<void()>& every_ms) {
    using clock = std::chrono::steady_clock;
    const auto wall0 = clock::now();
    const uint64_t cyc0 = avr_->cycle;
    const uint64_t limit = seconds > 0 ? cyc0 + uint64_t(seconds * kFcpu) : UINT64_MAX;
    uint64_t next_service = avr_->cycle;
    stop_ = false;
    if (opt_.profile_tick && profile_.empty()) profile_.assign(0x4000, 0);
    if (opt_.profile_tick && outside_profile_.empty()) outside_profile_.assign(0x4000, 0);
    while (!stop_ && avr_->cycle < limit) {
        const uint32_t pc = avr_->pc;
        const uint64_t c0 = avr_->cycle;
        const bool in_tick = opt_.profile_tick && (avr_->data[0x25] & 0x10);  // PORTB, PB4
        int state = avr_run(avr_);
        if (opt_.profile_tick && pc / 2 < profile_.size())
            (in_tick ? profile_ : outside_profile_)[pc / 2] += avr_->cycle - c0;
        if (state == cpu_Done || state == cpu_Crashed) return state != cpu_Crashed;
        if (avr_->cycle < next_service) continue;
        next_service = avr_->cycle + kFcpu / 1000;
        pty_->service();
        if (every_ms) every_ms();
        if (opt_.speed > 0) {
            const double sim_s = double(avr_->cycle - cyc0) / kFcpu / opt_.speed;
            const auto due = wall0 + std::chrono::duration<double>(sim_s);
            if (due > clock::now() + std::chrono::milliseconds(2)) std::this_thread::sleep_until(due);
        }
    }
    return true;
}

}  // namespace gl::hil
