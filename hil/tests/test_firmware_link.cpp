// HIL tests of the real firmware image (gl::Firmware on the ATmega328P target) through the host's
// own link code (gl::link::Client, the same one the trainer uses). They run on the simulated
// board, or on a real board when GAITLAB_HIL_PORT names its serial port; checks that need the
// board's pins or its reset/sensor knobs are simulated-board only and say so.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <memory>

#include "protocol/paper_gaits.h"
#include "hil_board.h"
#include "link/client.h"

using namespace gl;
using namespace gl::hil::test;
using namespace std::chrono_literals;

namespace {

// The board under test plus a connected client.
struct Rig {
    std::unique_ptr<SimulatedBoard> sim;  // null on a real board
    std::unique_ptr<link::Client> client;
    proto::HelloBody hello{};

    explicit Rig(const std::string& ina219 = "present", const std::string& eeprom = "") {
        std::string port = real_board_port();
        if (port.empty()) {
            BoardConfig c;
            c.elf = GAITLAB_AVR_FW_ELF;
            c.ina219 = ina219;
            c.eeprom_path = eeprom;
            sim = std::make_unique<SimulatedBoard>(c);
            port = sim->pty();
        }
        link::ClientOptions o;
        o.port = port;
        // SET_GAIT validates the whole foot path: ~0.55 s on the chip (and the simulation may run
        // slower than the wall clock on a busy machine).
        o.reply_timeout = std::chrono::milliseconds(1500);
        client = std::make_unique<link::Client>(o);
        hello = client->connect();
    }
    bool simulated() const { return sim != nullptr; }
    EdgeLog stop_and_log() {
        client->disconnect();
        sim->quit();
        return EdgeLog::load(sim->edges_path());
    }
};

[[maybe_unused]] bool needs_sim(const Rig& r) {
    if (r.simulated()) return true;
    MESSAGE("part skipped on the real board: needs the simulated board's pins or knobs");
    return false;
}

bool has_event(const std::vector<proto::EventWire>& ev, proto::EventCode c) {
    for (const auto& e : ev)
        if (e.code == static_cast<uint8_t>(c)) return true;
    return false;
}

}  // namespace

TEST_CASE("HELLO reports the reset cause: power-on at start, external after a reset") {
    Rig rig;
    CHECK(rig.hello.proto_major == proto::kProtocolMajor);
    CHECK(rig.hello.max_payload == proto::kMaxPayload);
    if (!rig.simulated()) {
        CHECK(rig.hello.reset_cause != static_cast<uint8_t>(proto::ResetCause::unknown));
        return;
    }
    CHECK(rig.hello.reset_cause == static_cast<uint8_t>(proto::ResetCause::power_on));
    CHECK((rig.hello.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    CHECK((rig.hello.flags & proto::kHelloFlagCalibrationDefaults) != 0);  // blank EEPROM: defaults
    rig.sim->control("reset");
    wait_board_ms(rig.sim.get(), 300);
    CHECK(rig.client->resets_seen() >= 1);
    proto::HelloBody h = rig.client->reconnect();
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::external));
    CHECK(uint16_t(h.boot_counter) == rig.hello.boot_counter + 1);
}

TEST_CASE("a missing INA219 is reported in HELLO and as an EVENT and a trial ends on it") {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board: needs the simulated sensor knob");
        return;
    }
    Rig rig("absent");
    CHECK((rig.hello.flags & proto::kHelloFlagCurrentSensorOk) == 0);
    rig.client->set_gait(gl::proto::paper_active_gait_wire());
    rig.client->set_keepalive(true);
    bool refused_or_ended = false;
    try {
        rig.client->start_trial(2, 1);
        auto done = wait_trial_done_board(*rig.client, rig.sim.get(), 2000);
        REQUIRE(done.has_value());
        CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::sensor_missing));
        refused_or_ended = true;
    } catch (const link::NackError&) {
        refused_or_ended = true;
    }
    CHECK(refused_or_ended);
    // The firmware re-probes once a second and reports the sensor again while it is missing.
    wait_board_ms(rig.sim.get(), 1500);
    CHECK(has_event(rig.client->take_events(), proto::EventCode::sensor_missing));
}

TEST_CASE("an INA219 that goes silent during a trial ends it, the background reads report the NACK") {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board: needs the simulated sensor knob");
        return;
    }
    // The tick takes the registers it put on the bus a tick before (the TWI handler chains the
    // reads): a sensor that stops answering fails the next take, the trial ends, the EVENT
    // carries the I2C status (1: address NACK).
    Rig rig("present");
    REQUIRE((rig.hello.flags & proto::kHelloFlagCurrentSensorOk) != 0);
    rig.client->set_gait(gl::proto::paper_active_gait_wire());
    rig.client->set_keepalive(true);
    rig.client->start_trial(20, 1);
    wait_board_ms(rig.sim.get(), 300);
    rig.sim->control("ina219 absent");
    auto done = wait_trial_done_board(*rig.client, rig.sim.get(), 2000);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::sensor_missing));
    CHECK(uint16_t(done->samples) >= 20);  // it was sampling at 100 Hz until then
    bool nack_event = false;
    for (const auto& e : rig.client->take_events())
        if (e.code == static_cast<uint8_t>(proto::EventCode::sensor_missing)) nack_event = nack_event || e.value == 1;
    CHECK(nack_event);
}

TEST_CASE("a corrupt EEPROM falls back to the defaults and HELLO says so") {
    if (!real_board_port().empty()) {
        MESSAGE("skipped on the real board: needs the simulated EEPROM image");
        return;
    }
    const std::string eeprom = temp_path("eeprom-corrupt") + ".bin";
    {
        std::ofstream f(eeprom, std::ios::binary);
        for (int i = 0; i < 1024; ++i) f.put(static_cast<char>((i * 37 + 11) & 0xFF));  // not a valid record
    }
    {
        Rig rig("present", eeprom);
        CHECK((rig.hello.flags & proto::kHelloFlagCalibrationDefaults) != 0);
        CHECK(has_event(rig.client->take_events(), proto::EventCode::storage_defaults));
        rig.client->disconnect();
    }
    std::remove(eeprom.c_str());
}

TEST_CASE("servo calibration saved to EEPROM survives a reset") {
    std::string eeprom = real_board_port().empty() ? temp_path("eeprom") + ".bin" : "";
    Rig rig("present", eeprom);
    proto::ServoIndexWire idx{3};
    proto::ServoCalWire cal{};
    {
        auto body = rig.client->command(idx);
        proto::Reader r(body.data(), body.size());
        REQUIRE(proto::read(r, cal));
    }
    proto::ServoCalWire changed = cal;
    changed.centre_us = static_cast<uint16_t>(cal.centre_us == 1530 ? 1470 : 1530);
    rig.client->command(changed);
    rig.client->command_empty(proto::kSaveCalibration);
    proto::HelloBody h{};
    if (rig.simulated()) {
        rig.sim->control("reset");
        wait_board_ms(rig.sim.get(), 300);
        h = rig.client->reconnect();
        CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::external));
    } else {
        h = rig.client->reconnect();  // opening the port resets an Arduino (DTR)
    }
    CHECK((h.flags & proto::kHelloFlagCalibrationDefaults) == 0);
    if (rig.simulated()) {
        // Booting with a stored calibration validates it (the deepest stack of a boot): the
        // stack must keep clear of the statics with a margin, or it corrupts them.
        const uint64_t free_stack = rig.sim->stat("stack_free");
        MESSAGE("stack after a boot that loads the calibration: " << rig.sim->stat("stack_used") << " B used, "
                                                                  << free_stack << " B never touched");
        CHECK(free_stack >= 128);
    }
    auto body = rig.client->command(idx);
    proto::Reader r(body.data(), body.size());
    proto::ServoCalWire back{};
    REQUIRE(proto::read(r, back));
    CHECK(uint16_t(back.centre_us) == uint16_t(changed.centre_us));
    CHECK(uint16_t(back.min_us) == uint16_t(changed.min_us));
    CHECK(uint16_t(back.max_us) == uint16_t(changed.max_us));
    // Put the original back so a real board is left as it was.
    rig.client->command(cal);
    rig.client->command_empty(proto::kSaveCalibration);
    if (!eeprom.empty()) {
        rig.client->disconnect();
        rig.sim->quit();
        std::remove(eeprom.c_str());
    }
}
