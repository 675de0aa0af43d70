// The control tick's timing, with the test calling tick() and poll() itself (fake_board.h): the
// telemetry schedule under a tick's real lateness, the watchdog fed by completed ticks alone,
// and the receive ring's losses reported as EVENT rx_overrun.
#include <doctest/doctest.h>

#include <algorithm>
#include <initializer_list>
#include <vector>

#include "fake_board.h"

using namespace gl;
using gl::test::FakeBoard;

namespace {

// How late a tick's clock reading comes after its timer flag: the main loop finishes the poll
// pass it is in (a telemetry frame's encoding, a short command) before it takes the flag. Up to
// 0.6 ms, pseudo-random and reproducible.
constexpr uint32_t kJitterMaxUs = 600;
struct Lateness {
    uint32_t state = 12345;
    uint32_t next() {
        state = state * 1103515245u + 12345u;
        return (state >> 8) % (kJitterMaxUs + 1);
    }
};

// Runs the board tick by tick for `ticks` ticks from tick index `first` on (the tick's nominal
// time first * 10 ms), each tick followed by a poll; returns the clock at which each TELEMETRY
// frame came out.
void run_ticks(FakeBoard& b, Lateness& late, uint64_t first, uint64_t ticks, std::vector<uint32_t>& telemetry_at) {
    for (uint64_t k = first; k < first + ticks; ++k) {
        b.clock.now = static_cast<uint32_t>(k * kTickPeriodUs + late.next());
        b.fw.tick(k % kTicksPerServoFrame == 0);
        b.fw.poll();
        for (const proto::Frame& f : b.take_frames())
            if (f.type == proto::kTelemetry) telemetry_at.push_back(b.clock.now);
    }
}

}  // namespace

TEST_CASE("telemetry comes every period on average, within a tick each time, however late the ticks run") {
    for (uint16_t period_ms : {50, 100, 25, 70}) {
        CAPTURE(period_ms);
        FakeBoard b;
        b.send(proto::LinkConfigWire{0, period_ms});
        b.fw.poll();
        b.take_frames();
        Lateness late;
        std::vector<uint32_t> at;
        const uint64_t ticks = 205ull * period_ms / 10;  // ~205 periods
        run_ticks(b, late, 1, ticks, at);
        REQUIRE(at.size() >= 100);
        const double mean_ms = (at.back() - at.front()) / 1000.0 / (at.size() - 1);
        MESSAGE("period " << period_ms << " ms: " << at.size() << " frames, mean interval " << mean_ms << " ms");
        CHECK(mean_ms == doctest::Approx(period_ms).epsilon(0.2 / period_ms));  // within 0.2 ms
        uint32_t worst = 0;
        for (size_t i = 1; i < at.size(); ++i) {
            const uint32_t d = at[i] - at[i - 1];
            const uint32_t off = d > period_ms * 1000u ? d - period_ms * 1000u : period_ms * 1000u - d;
            worst = std::max(worst, off);
        }
        CHECK(worst <= kTickPeriodUs + kJitterMaxUs);  // never more than a tick off
        CHECK(at.size() >= 204);
    }
}

TEST_CASE("after a stall of several periods without ticks the telemetry starts again without a burst") {
    FakeBoard b;
    b.send(proto::LinkConfigWire{0, 50});
    b.fw.poll();
    Lateness late;
    std::vector<uint32_t> before, after;
    run_ticks(b, late, 1, 100, before);   // 1 s
    run_ticks(b, late, 131, 100, after);  // no tick from 1.01 s to 1.31 s (a long command)
    REQUIRE(before.size() >= 15);
    REQUIRE(after.size() >= 15);
    CHECK(after.front() - before.back() >= 300000u);  // nothing could be sent during the stall
    for (size_t i = 1; i < after.size(); ++i) {
        CAPTURE(i);
        CHECK(after[i] - after[i - 1] >= 50000u - kTickPeriodUs - kJitterMaxUs);  // one a period, no catch-up
    }
}

TEST_CASE("the watchdog is fed by completed ticks only, never by poll()") {
    FakeBoard b;
    REQUIRE(b.system.kicks == 0);  // begin() does not feed it either
    // The main loop polls and answers commands, but no tick comes (a stopped timer): no kick.
    int answered = 0;
    for (int i = 0; i < 2000; ++i) {
        if (i % 20 == 0) b.send(proto::PingWire{});
        b.clock.now += 5;
        b.fw.poll();
        for (const proto::Frame& f : b.take_frames()) answered += f.type == proto::kAck;
    }
    CHECK(answered == 100);
    CHECK(b.system.kicks == 0);
    // Each completed tick kicks exactly once.
    for (int k = 1; k <= 50; ++k) {
        b.clock.now = static_cast<uint32_t>(k * kTickPeriodUs);
        b.fw.tick(k % 2 == 0);
        CHECK(b.system.kicks == static_cast<uint64_t>(k));
        for (int i = 0; i < 10; ++i) b.fw.poll();
    }
    CHECK(b.system.kicks == 50);
}

TEST_CASE(
    "bytes the receive ring lost are reported as EVENT rx_overrun, at most every 100 ms, with the count since the last") {
    FakeBoard b;
    b.take_frames();
    auto overruns = [&](std::vector<std::pair<uint64_t, uint16_t>>& got, uint64_t k) {
        for (const proto::Frame& f : b.take_frames()) {
            proto::EventWire e{};
            if (f.type == proto::kEvent && proto::decode(f, e) &&
                e.code == static_cast<uint8_t>(proto::EventCode::rx_overrun))
                got.emplace_back(k, uint16_t(e.value));
        }
    };
    std::vector<std::pair<uint64_t, uint16_t>> got;
    // Nothing lost: nothing reported.
    for (uint64_t k = 1; k <= 50; ++k) {
        b.clock.now = static_cast<uint32_t>(k * kTickPeriodUs);
        b.fw.tick(k % 2 == 0);
        b.fw.poll();
        overruns(got, k);
    }
    CHECK(got.empty());
    // 57 bytes lost at once, then 5 more every tick for 40 ticks: one EVENT per 10 ticks, each
    // with what was lost since the one before; all 257 reported.
    b.uart.lost = 57;
    for (uint64_t k = 51; k <= 140; ++k) {
        if (k > 51 && k <= 91) b.uart.lost = static_cast<uint16_t>(b.uart.lost + 5);
        b.clock.now = static_cast<uint32_t>(k * kTickPeriodUs);
        b.fw.tick(k % 2 == 0);
        b.fw.poll();
        overruns(got, k);
    }
    REQUIRE(got.size() >= 4);
    unsigned total = 0;
    for (size_t i = 0; i < got.size(); ++i) {
        total += got[i].second;
        CHECK(got[i].second > 0);
        if (i > 0) CHECK(got[i].first - got[i - 1].first >= 10);  // 100 ms apart at least
    }
    CHECK(got.front().first <= 51 + 10);  // the first within 100 ms
    CHECK(total == 57 + 40 * 5);
}
