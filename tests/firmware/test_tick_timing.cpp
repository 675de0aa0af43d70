// The firmware core driven tick by tick by the test itself (fake_board.h): the watchdog fed by
// completed ticks alone, and the receive ring's losses reported as EVENT rx_overrun.
#include <doctest/doctest.h>

#include <utility>
#include <vector>

#include "fake_board.h"

using namespace gl;
using gl::test::FakeBoard;

TEST_CASE("the watchdog is fed by completed ticks only, never by poll()") {
    FakeBoard b;
    REQUIRE(b.system.kicks == 0);   // begin() does not feed it either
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

TEST_CASE("bytes the receive ring lost are reported as EVENT rx_overrun, at most every 100 ms, with the count since the last") {
    FakeBoard b;
    b.take_frames();
    auto overruns = [&](std::vector<std::pair<uint64_t, uint16_t>>& got, uint64_t k) {
        for (const proto::Frame& f : b.take_frames()) {
            proto::EventWire e{};
            if (f.type == proto::kEvent && proto::decode(f, e) && e.code == static_cast<uint8_t>(proto::EventCode::rx_overrun))
                got.emplace_back(k, e.value);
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
        if (i > 0) CHECK(got[i].first - got[i - 1].first >= 10);   // 100 ms apart at least
    }
    CHECK(got.front().first <= 51 + 10);   // the first within 100 ms
    CHECK(total == 57 + 40 * 5);
}
