// The firmware core driven tick by tick by the test itself (fake_board.h): the watchdog fed by
// completed ticks alone.
#include <doctest/doctest.h>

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

