// HIL tests of the firmware image's watchdog and receive path on the simulated board (its knobs:
// the Timer1 interrupt, the EEPROM's write time, the simulated clock), waiting in simulated time.
#include <doctest/doctest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "hil_board.h"
#include "link/client.h"
#include "protocol/frame.h"

using namespace gl;
using namespace gl::hil::test;
using namespace std::chrono_literals;

namespace {

constexpr double kFcpu = 16e6;

bool skip_on_real_board() {
    if (real_board_port().empty()) return false;
    MESSAGE("skipped: GAITLAB_HIL_PORT is set and this test needs the simulated board's knobs");
    return true;
}

struct Rig {
    std::unique_ptr<SimulatedBoard> sim;
    std::unique_ptr<link::Client> client;
    proto::HelloBody hello{};

    Rig() {
        BoardConfig c;
        c.elf = GAITLAB_AVR_FW_ELF;
        sim = std::make_unique<SimulatedBoard>(c);
        link::ClientOptions o;
        o.port = sim->pty();
        o.reply_timeout = std::chrono::milliseconds(1500);  // a SAVE_CALIBRATION is ~0.45 s
        client = std::make_unique<link::Client>(o);
        hello = client->connect();
    }
    double sim_s() { return double(sim->stat("cycle")) / kFcpu; }
    // Until done() or the board's clock has run `seconds` on from now (each look at the clock is
    // a round trip to the board, ~10 ms of its time); false if done() never came. The wall-clock
    // limit only ends a board that stopped running.
    bool wait_sim(double seconds, const std::function<bool()>& done) {
        const double until = sim_s() + seconds;
        const auto give_up = std::chrono::steady_clock::now() + 120s;
        while (std::chrono::steady_clock::now() < give_up) {
            if (done()) return true;
            if (sim_s() >= until) return done();
        }
        return false;
    }
};

std::vector<proto::EventWire> events_of(const std::vector<proto::EventWire>& ev, proto::EventCode c) {
    std::vector<proto::EventWire> out;
    for (const auto& e : ev)
        if (e.code == static_cast<uint8_t>(c)) out.push_back(e);
    return out;
}

}  // namespace

TEST_CASE("a stopped Timer1 tick is caught by the watchdog: the board boots again, reset cause watchdog") {
    if (skip_on_real_board()) return;
    Rig rig;
    REQUIRE(rig.hello.reset_cause == static_cast<uint8_t>(proto::ResetCause::power_on));
    rig.client->take_events();
    // Alive and ticking for a second first: no reset.
    REQUIRE_FALSE(rig.wait_sim(1.0, [&] { return rig.client->resets_seen() > 0; }));
    rig.client->ping();
    const double stopped_at = rig.sim_s();
    rig.sim->control("timer1-stop");
    // The main loop goes on polling (and answers PINGs) but no tick completes: the 1 s watchdog
    // must bite, though poll() runs all the time.
    const bool reset = rig.wait_sim(2.5, [&] { return rig.client->resets_seen() > 0; });
    const double reset_seen_at = rig.sim_s();
    REQUIRE(reset);
    MESSAGE("tick stopped at " << stopped_at << " s, the new boot's HELLO seen by " << reset_seen_at
                               << " s (simulated)");
    CHECK(reset_seen_at - stopped_at >= 1.0);  // WDTO_1S: 1.024 s without a kick
    const proto::HelloBody h = rig.client->hello();
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::watchdog));
    CHECK(h.boot_counter == rig.hello.boot_counter + 1);
    std::vector<proto::EventWire> seen;
    REQUIRE(rig.wait_sim(0.5, [&] {
        for (const auto& e : rig.client->take_events()) seen.push_back(e);
        return !events_of(seen, proto::EventCode::watchdog_reset).empty();
    }));
    // The new boot runs normally: its tick is back (the reset restored Timer1).
    CHECK(rig.client->status().state == static_cast<uint8_t>(proto::DeviceState::idle));
}

TEST_CASE("SAVE_CALIBRATION's EEPROM writes (~0.45 s without a tick) do not reset the board") {
    if (skip_on_real_board()) return;
    Rig rig;  // a blank EEPROM: the first save writes every byte of the record
    const double before = rig.sim_s();
    rig.client->command_empty(proto::kSaveCalibration);
    const double acked = rig.sim_s();
    MESSAGE("SAVE_CALIBRATION answered within " << (acked - before) << " s of simulated time");
    CHECK(acked - before >= 0.4);  // 134 bytes at 3.4 ms each: the save really took its time
    // Well past the watchdog's 1 s after the save began: no reset, the calibration is stored.
    CHECK_FALSE(rig.wait_sim(1.5, [&] { return rig.client->resets_seen() > 0; }));
    const proto::HelloBody h = rig.client->reconnect();
    CHECK(uint16_t(h.boot_counter) == uint16_t(rig.hello.boot_counter));  // the same boot
    CHECK(h.reset_cause == static_cast<uint8_t>(proto::ResetCause::power_on));
    CHECK((h.flags & proto::kHelloFlagCalibrationDefaults) == 0);
}

TEST_CASE(
    "bytes sent during a long EEPROM save overrun the 47-byte receive ring and are reported as EVENT rx_overrun") {
    if (skip_on_real_board()) return;
    Rig rig;
    rig.client->take_events();
    // A second handle on the port for raw bytes: SAVE_CALIBRATION and right behind it 200 flush
    // bytes (0x00: empty frames, harmless). They arrive at line rate while the save runs: the
    // ring keeps 47, the other 153 are lost.
    SerialLines raw(rig.sim->pty());
    proto::Frame save;
    REQUIRE(proto::encode_empty(proto::kSaveCalibration, save, 200));
    std::vector<uint8_t> bytes(1 + proto::kMaxEncodedFrame, 0);
    const size_t n = proto::encode_frame(save, bytes.data() + 1, bytes.size() - 1);
    REQUIRE(n > 0);
    bytes.resize(1 + n);
    bytes.insert(bytes.end(), 200, 0x00);
    raw.write_raw(bytes.data(), bytes.size());
    std::vector<proto::EventWire> overruns;
    REQUIRE(rig.wait_sim(1.5, [&] {
        for (const auto& e : events_of(rig.client->take_events(), proto::EventCode::rx_overrun)) overruns.push_back(e);
        return !overruns.empty();
    }));
    // One EVENT with the count; none after it while nothing more is lost.
    CHECK_FALSE(rig.wait_sim(0.5, [&] {
        for (const auto& e : events_of(rig.client->take_events(), proto::EventCode::rx_overrun)) overruns.push_back(e);
        return overruns.size() > 1;
    }));
    REQUIRE(overruns.size() == 1);
    CHECK(uint16_t(overruns[0].value) == 200 - 47);
    CHECK(rig.client->resets_seen() == 0);
    rig.client->ping();  // the link works on
}
