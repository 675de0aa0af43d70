// Bring-up image: the target layer on its own, driven by a line-based text monitor, for checking
// a new board (and for the HIL/bench runs that exercise the HAL without the firmware core).
//
//   boot:            "HELLO bringup reset=<cause> flags=0x<MCUSR>"
//   P <ch> <us>      set a servo pulse width (0 = off)          -> "OK"
//   I                read INA219 shunt/bus/current (0x40)      -> "I <status> <reg1> <reg2> <reg4>"
//   E <addr> <byte>  write one EEPROM byte                     -> "OK"
//   R <addr>         read one EEPROM byte                      -> "R <addr> <byte>"
//   T                tick statistics                           -> "T <ticks> <max> <mean> <overruns>"
//   L <0|1>          sample the INA219 every tick (I2C load)   -> "OK"
//   H                hang (stop ticking): the watchdog resets the board
// Anything else answers "ERR <line>".
#include <stdlib.h>
#include <string.h>
#include "board_loop.h"

namespace {
using namespace gl;

const char* cause_name(hal::ResetCause c) {
    switch (c) {
    case hal::ResetCause::power_on: return "power_on";
    case hal::ResetCause::external: return "external";
    case hal::ResetCause::brown_out: return "brown_out";
    case hal::ResetCause::watchdog: return "watchdog";
    case hal::ResetCause::software: return "software";
    default: return "unknown";
    }
}

class BringUp {
public:
    explicit BringUp(avr::BoardParts& parts) : p_(parts), b_(parts.board) {}

    void begin() {
        say("HELLO bringup reset=");
        say(cause_name(b_.system.reset_cause()));
        say(" flags=0x");
        hex(p_.system.reset_flags());
        say("\n");
    }

    void poll() {
        uint8_t c;
        while (b_.uart.read(&c, 1) == 1) {
            if (c == '\r') continue;
            if (c == '\n') {
                line_[len_] = 0;
                command();
                len_ = 0;
            } else if ((size_t)len_ + 1 < sizeof line_) {
                line_[len_++] = (char)c;
            }
        }
        if (hang_)
            for (;;) {
            }
    }

    void tick(bool) {
        if (sample_) read_ina219(nullptr);
        b_.system.watchdog_kick();  // after each tick only, as the firmware (board_loop.h)
    }

private:
    void say(const char* s) {
        size_t n = strlen(s);
        while (b_.uart.write_space() < n) {
        }  // bring-up only: wait for room
        b_.uart.write((const uint8_t*)s, n);
    }
    void num(uint32_t v) {
        char buf[12];
        ultoa(v, buf, 10);
        say(buf);
    }
    void hex(uint8_t v) {
        char buf[4];
        buf[0] = "0123456789abcdef"[v >> 4];
        buf[1] = "0123456789abcdef"[v & 15];
        buf[2] = 0;
        say(buf);
    }

    hal::I2cStatus read_reg(uint8_t reg, uint16_t& out) {
        uint8_t rx[2] = {0, 0};
        hal::I2cStatus s = b_.i2c.transfer(0x40, &reg, 1, rx, 2);
        out = (uint16_t)((rx[0] << 8) | rx[1]);
        return s;
    }
    void read_ina219(uint16_t* regs) {
        uint16_t r[3] = {0, 0, 0};
        static const uint8_t addr[3] = {1, 2, 4};
        hal::I2cStatus s = hal::I2cStatus::ok;
        for (uint8_t i = 0; i < 3 && s == hal::I2cStatus::ok; ++i) s = read_reg(addr[i], r[i]);
        last_status_ = (uint8_t)s;
        if (regs) memcpy(regs, r, sizeof r);
    }

    void command() {
        char* rest = line_ + 1;
        long a = strtol(rest, &rest, 0);
        long v = strtol(rest, &rest, 0);
        switch (line_[0]) {
        case 'P':
            if (a < 0 || a >= hal::kServoCount || v < 0 || v > 3000) break;
            b_.servos.set_pulse_us((uint8_t)a, (uint16_t)v);
            say("OK\n");
            return;
        case 'I': {
            uint16_t r[3];
            read_ina219(r);
            say("I ");
            num(last_status_);
            for (uint8_t i = 0; i < 3; ++i) {
                say(" ");
                num(r[i]);
            }
            say("\n");
            return;
        }
        case 'E':
            if (a < 0 || a >= 1024 || v < 0 || v > 255) break;
            {
                uint8_t byte = (uint8_t)v;
                b_.storage.write((uint16_t)a, &byte, 1);
            }
            say("OK\n");
            return;
        case 'R':
            if (a < 0 || a >= 1024) break;
            {
                uint8_t byte = 0;
                b_.storage.read((uint16_t)a, &byte, 1);
                say("R ");
                num((uint32_t)a);
                say(" ");
                num(byte);
                say("\n");
            }
            return;
        case 'T': {
            avr::TickMeter& m = avr::tick_meter();
            say("T ");
            num(m.ticks);
            say(" ");
            num(m.max_cycles);
            say(" ");
            num(m.mean_cycles());
            say(" ");
            num(avr::servo_frame().overruns());
            say("\n");
            return;
        }
        case 'L':
            sample_ = a != 0;
            say("OK\n");
            return;
        case 'H':
            say("OK\n");
            hang_ = true;
            return;
        default: break;
        }
        say("ERR ");
        say(line_);
        say("\n");
    }

    avr::BoardParts& p_;
    const hal::Board& b_;
    char line_[32];
    uint8_t len_ = 0;
    uint8_t last_status_ = 0;
    bool sample_ = false;
    bool hang_ = false;
};

avr::BoardParts g_parts;
}  // namespace

int main() {
    avr::start_peripherals(g_parts);
    BringUp app(g_parts);
    app.begin();
    for (;;) avr::loop_once<true>(app, g_parts);
}
