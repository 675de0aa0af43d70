// Two firmware objects with different geometries in one process, interleaved or on two threads
// at once, answer and move exactly as each does alone: nothing of one board's IK is the other's.
#include <doctest/doctest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "fake_board.h"

using namespace gl;
using gl::test::FakeBoard;

namespace {

// The default robot, and one a third larger in every length (another IK grid, annulus, margin).
const proto::GeometryWire kLarge{2, 4800, 6100, 9500, 1200, 11000, 2500, 300, 2000, 600};

// Foot targets swept over a leg's workspace and past it (some HOLD_POSE commands are refused as
// unreachable), scaled to the robot.
proto::HoldPoseWire pose(int i, double scale) {
    proto::HoldPoseWire w{};
    w.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        const int k = i * 7 + leg * 13;
        proto::hold_foot_x(w, leg) = static_cast<int16_t>(scale * (-4000 + (k * 373) % 8000));
        proto::hold_foot_y(w, leg) = static_cast<int16_t>(scale * -(5500 + (k * 211) % 6000));
    }
    proto::hold_back(w) = static_cast<int16_t>((i * 97) % 2000 - 1000);
    return w;
}

// What a board shows the world after one HOLD_POSE and a servo frame: the reply type and, if
// NACKed, the leg it names, then the nine pulse widths.
struct Step {
    uint8_t reply, param;
    uint16_t width[hal::kServoCount];
    bool operator==(const Step& o) const {
        if (reply != o.reply || param != o.param) return false;
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch)
            if (width[ch] != o.width[ch]) return false;
        return true;
    }
};

struct Robot {
    FakeBoard b;
    double scale;
    uint64_t tick = 0;
    explicit Robot(bool large) : scale(large ? 1.4 : 1.0) {
        if (large) {
            b.send(kLarge);
            b.fw.poll();
            int acks = 0;  // after the boot's HELLO and EVENTs
            for (const proto::Frame& f : b.take_frames())
                acks += f.type == proto::kAck && f.payload[0] == proto::kSetGeometry;
            REQUIRE(acks == 1);
        }
    }
    Step step(int i) {
        b.send(pose(i, scale));
        b.fw.poll();
        Step s{};
        for (const proto::Frame& f : b.take_frames()) {
            if (f.type != proto::kAck && f.type != proto::kNack) continue;
            s.reply = f.type;
            if (f.type == proto::kNack) s.param = f.payload[2];
        }
        for (int k = 0; k < 2; ++k) {  // one servo frame: its motion tick moves the pulses
            ++tick;
            b.clock.now = static_cast<uint32_t>(tick * kTickPeriodUs);
            b.fw.tick(tick % kTicksPerServoFrame == 0);
        }
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) s.width[ch] = b.servos.width[ch];
        return s;
    }
};

constexpr int kSteps = 2000;

std::vector<Step> alone(bool large) {
    Robot r(large);
    std::vector<Step> v;
    v.reserve(kSteps);
    for (int i = 0; i < kSteps; ++i) v.push_back(r.step(i));
    return v;
}

}  // namespace

TEST_CASE("two boards with different geometries, interleaved command by command, move as each does alone") {
    const std::vector<Step> ref_a = alone(false), ref_b = alone(true);
    int acked = 0, nacked = 0, differ = 0;
    for (int i = 0; i < kSteps; ++i) {
        acked += ref_a[i].reply == proto::kAck;
        nacked += ref_a[i].reply == proto::kNack;
        differ += !(ref_a[i] == ref_b[i]);
    }
    REQUIRE(acked > kSteps / 4);  // the sweep holds poses and refuses others
    REQUIRE(nacked > kSteps / 10);
    REQUIRE(differ > kSteps / 2);  // the two robots answer differently
    Robot a(false), b(true);
    int wrong = 0;
    for (int i = 0; i < kSteps; ++i) {
        wrong += !(a.step(i) == ref_a[i]);
        wrong += !(b.step(i) == ref_b[i]);
    }
    CHECK(wrong == 0);
}

TEST_CASE("two boards with different geometries on two threads at once move as each does alone") {
    const std::vector<Step> ref_a = alone(false), ref_b = alone(true);
    std::atomic<int> go{0};
    std::atomic<int> wrong_a{0}, wrong_b{0};
    auto run = [&](bool large, const std::vector<Step>& ref, std::atomic<int>& wrong) {
        Robot r(large);
        ++go;
        while (go.load() < 2) {
        }
        int w = 0;
        for (int i = 0; i < kSteps; ++i) w += !(r.step(i) == ref[i]);
        wrong = w;
    };
    for (int round = 0; round < 4; ++round) {
        go = 0;
        std::thread ta(run, false, std::cref(ref_a), std::ref(wrong_a));
        std::thread tb(run, true, std::cref(ref_b), std::ref(wrong_b));
        ta.join();
        tb.join();
        CAPTURE(round);
        CHECK(wrong_a.load() == 0);
        CHECK(wrong_b.load() == 0);
    }
}
