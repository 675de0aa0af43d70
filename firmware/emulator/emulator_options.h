// Everything that makes one emulated board different from another.
#pragma once
#include <cstdint>
#include <string>

#include "core/hal.h"
#include "pty_uart.h"
#include "sim_clock.h"
#include "sim_ina219.h"
#include "sim_servos.h"

namespace gl::emu {

struct EmulatorOptions {
    std::string eeprom_path;  // empty: EEPROM in memory only
    hal::ResetCause reset_cause = hal::ResetCause::power_on;
    ClockMode clock = ClockMode::stepped;
    ServoModelParams servo;
    PowerModelParams power;  // supply voltage, current model, noise
    bool ina219_present = true;
    bool ina219_nack = false;  // present but NACKs every data byte
    uint8_t ina219_address = 0x40;
    float shunt_ohm = 0.1f;
    UartOptions uart;
    uint32_t poll_interval_us = 1000;  // main-loop granularity in board time
    uint32_t watchdog_timeout_us = 0;  // 0: off; e.g. 250000 to arm it
};

// "power_on" -> ResetCause::power_on etc.; throws std::invalid_argument naming the bad text.
hal::ResetCause parse_reset_cause(const std::string& text);
const char* reset_cause_name(hal::ResetCause cause);

}  // namespace gl::emu
