#include "sim_board.h"

#include <avr_eeprom.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_cycle_timers.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gl::hil {

namespace {
constexpr uint32_t kFcpu = 16000000;
constexpr uint16_t kEepromSize = 1024;
}  // namespace

SensorMode parse_sensor_mode(const std::string& s) {
    if (s == "present") return SensorMode::present;
    if (s == "absent") return SensorMode::absent;
    if (s == "nack") return SensorMode::nack;
    throw std::invalid_argument("INA219 mode '" + s + "' is not one of present, absent, nack");
}

SimBoard::SimBoard(const SimBoardOptions& opt) : opt_(opt) {
    elf_firmware_t fw{};
    // simavr's loader chats on stdout, which carries our own protocol: send it to stderr.
    std::fflush(stdout);
    const int saved_stdout = dup(STDOUT_FILENO);
    dup2(STDERR_FILENO, STDOUT_FILENO);
    const int rc = elf_read_firmware(opt.elf.c_str(), &fw);
    std::fflush(stdout);
    dup2(saved_stdout, STDOUT_FILENO);
    close(saved_stdout);
    if (rc != 0) throw std::runtime_error("cannot read firmware ELF " + opt.elf);
    avr_ = avr_make_mcu_by_name("atmega328p");
    if (!avr_) throw std::runtime_error("simavr has no atmega328p core");
    avr_init(avr_);
    avr_->frequency = kFcpu;
    avr_load_firmware(avr_, &fw);
    static_end_ = 0x100 + fw.datasize + fw.bsssize;
    avr_->log = LOG_WARNING;

    load_ = std::make_unique<ServoLoadModel>(kFcpu);
    twi_ = std::make_unique<Ina219TwiSlave>(avr_, ina_);
    pty_ = std::make_unique<UartPtyBridge>(avr_, opt.pty_link);
    pins_ = std::make_unique<PinRecorder>(avr_, opt.edges_path, [this](int ch, double w, uint64_t cyc) {
        load_->pulse(ch, w, cyc);
        ina_.set_truth(float(load_->current_ma(cyc)), float(load_->bus_v(cyc)));
    });
    set_sensor(opt.sensor);
    ina_.set_truth(float(load_->current_ma(0)), float(load_->bus_v(0)));
    if (!opt.eeprom_path.empty()) load_eeprom();
}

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
}

void SimBoard::load_eeprom() {
    std::ifstream in(opt_.eeprom_path, std::ios::binary);
    if (!in) return;   // first run: the chip's EEPROM starts blank (0xFF)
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
    avr_reset(avr_);
    avr_regbit_clear(avr_, avr_->reset_flags.porf);
    avr_regbit_set(avr_, avr_->reset_flags.extrf);
}

void SimBoard::reset_power_on() {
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
        const bool in_tick = opt_.profile_tick && (avr_->data[0x25] & 0x10);   // PORTB, PB4
        int state = avr_run(avr_);
        if (opt_.profile_tick && pc / 2 < profile_.size()) (in_tick ? profile_ : outside_profile_)[pc / 2] += avr_->cycle - c0;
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
