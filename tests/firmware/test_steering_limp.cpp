// SET_STEERING and LIMP (docs/protocol.md sections 3.4 and 5, SteeringWire): the per-side stride
// scale of the foot path, its composition with START_TRIAL's direction, its switch during a trial
// (no commanded joint angle jumps further than the gait's own frame-to-frame step), its NACKs,
// its reset at the end of a trial; LIMP from every state.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <initializer_list>
#include <iterator>
#include <vector>

#include "board_fixture.h"
#include "core/defaults.h"
#include "core/firmware.h"
#include "core/foot_path.h"
#include "core/motion.h"

using namespace gl;
using namespace gl::test;

namespace {

using State = proto::DeviceState;
constexpr uint8_t u8(State s) { return static_cast<uint8_t>(s); }
constexpr uint8_t kBadParameter = static_cast<uint8_t>(proto::NackCode::bad_parameter);

uint8_t state(Board& b) {
    proto::StatusWire s{};
    REQUIRE(proto::decode_ack(b.cmd_empty(proto::kGetStatus), s));
    return s.state;
}

using Angles = std::array<int32_t, hal::kServoCount>;
Angles targets(const Board& b) {
    Angles a{};
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) a[ch] = b.board.firmware()->target_angle_q16(ch);
    return a;
}
using Pulses = std::array<uint16_t, hal::kServoCount>;
Pulses pulses(const Board& b) {
    Pulses p{};
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) p[ch] = b.board.firmware()->servo_pulse_us(ch);
    return p;
}

// A trial of the gait g on a fresh board with the given steering and direction, its commanded
// joint angles and pulses sampled every 10 ms tick for ms. Every board gets the same commands at
// the same times (SET_STEERING included, 100/100 for the unsteered ones), so the trials start on
// the same tick phase and their samples are the same instants of the gait.
struct Run {
    std::vector<Angles> angles;
    std::vector<Pulses> pulses;
};
// With change_at_ms, a second SET_STEERING (change) at that time of the trial.
Run steered_trial(const proto::GaitWire& g, int8_t left, int8_t right, int8_t dir, double ms = 2000,
                  double change_at_ms = -1, proto::SteeringWire change = {100, 100}) {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    REQUIRE(is_ack(b.cmd(g)));
    REQUIRE(is_ack(b.cmd(proto::SteeringWire{left, right})));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, dir})));
    Run r;
    for (double t = 0; t < ms; t += 10) {
        if (t == change_at_ms) REQUIRE(is_ack(b.cmd(change)));
        b.advance_ms(10);
        r.angles.push_back(targets(b));
        r.pulses.push_back(pulses(b));
    }
    return r;
}

bool is_right(uint8_t ch) { return ch >= 4 && ch < 8; }  // RH 4/5, RF 6/7

// The largest change of each channel's commanded angle from one sample to the next.
Angles max_step(const std::vector<Angles>& v) {
    Angles m{};
    for (size_t i = 1; i < v.size(); ++i)
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) m[ch] = std::max(m[ch], std::abs(v[i][ch] - v[i - 1][ch]));
    return m;
}

}  // namespace

TEST_CASE("steer_scale_q8: +-100 % is +-256 exactly, every percentage within one unit of pct x 2.56") {
    CHECK(steer_scale_q8(100) == 256);
    CHECK(steer_scale_q8(-100) == -256);
    CHECK(steer_scale_q8(0) == 0);
    CHECK(steer_scale_q8(50) == 128);
    CHECK(steer_scale_q8(-50) == -128);
    for (int pct = -100; pct <= 100; ++pct) {
        CAPTURE(pct);
        const int k = steer_scale_q8(static_cast<int8_t>(pct));
        CHECK(std::abs(k - pct * 2.56) < 1.0);
        CHECK(k == -steer_scale_q8(static_cast<int8_t>(-pct)));  // symmetric: a side reversed is its mirror
    }
}

TEST_CASE("foot_target_scaled_q multiplies the horizontal excursion about x_offset and keeps the height") {
    FirmwareConfig fw{};
    default_firmware_config(fw);
    FootPathQ p;
    prepare_foot_path_q(fw.geometry, proto::paper_active_gait_wire(), p);
    for (uint8_t leg = 0; leg < 4; ++leg) {
        for (uint32_t s = 0; s < 65536; s += 997) {
            for (bool stance : {true, false}) {
                const PhaseQ ph{stance, static_cast<uint16_t>(s)};
                const FootTargetQ fwd = foot_target_q(p, leg, ph, 1);
                const FootTargetQ bwd = foot_target_q(p, leg, ph, -1);
                const int32_t dx = fwd.x_q8 - p.x_offset_q8;
                CAPTURE(int(leg));
                CAPTURE(s);
                CAPTURE(stance);
                // +-256: the forward and the backward path to the bit.
                FootTargetQ t;
                foot_target_scaled_q(p, leg, ph, 256, t);
                CHECK(t.x_q8 == fwd.x_q8);
                CHECK(t.y_q8 == fwd.y_q8);
                foot_target_scaled_q(p, leg, ph, -256, t);
                CHECK(t.x_q8 == bwd.x_q8);
                CHECK(t.y_q8 == bwd.y_q8);
                for (int16_t k : std::initializer_list<int16_t>{128, 102, 0, -51, -192}) {
                    CAPTURE(k);
                    foot_target_scaled_q(p, leg, ph, k, t);
                    CHECK(t.y_q8 == fwd.y_q8);
                    CHECK(std::abs(t.x_q8 - p.x_offset_q8 - dx * k / 256.0) <= 1.0);
                }
            }
        }
    }
}

TEST_CASE("a steered trial: each side plays the gait in the direction of direction x its scale's sign") {
    const proto::GaitWire g = proto::paper_active_gait_wire();
    const Run fwd = steered_trial(g, 100, 100, 1);
    const Run bwd = steered_trial(g, 100, 100, -1);
    // The trials move: the forward and backward gaits differ on every leg channel.
    for (uint8_t ch = 0; ch < 8; ++ch) {
        bool differ = false;
        for (size_t i = 0; i < fwd.angles.size(); ++i) differ |= fwd.angles[i][ch] != bwd.angles[i][ch];
        CHECK_MESSAGE(differ, "channel " << int(ch));
    }
    // 100/-100 forward: the left legs walk forward, the right legs backward (a turn in place).
    const Run turn = steered_trial(g, 100, -100, 1);
    // -100/-100 forward is the backward gait, -100/-100 backward the forward one.
    const Run neg_fwd = steered_trial(g, -100, -100, 1);
    const Run neg_bwd = steered_trial(g, -100, -100, -1);
    // -100/100 backward: left forward, right backward again.
    const Run turn_bwd = steered_trial(g, -100, 100, -1);
    REQUIRE(turn.angles.size() == fwd.angles.size());
    for (size_t i = 0; i < fwd.angles.size(); ++i) {
        CAPTURE(i);
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
            CAPTURE(int(ch));
            const Run& side = is_right(ch) ? bwd : fwd;
            CHECK(turn.angles[i][ch] == side.angles[i][ch]);
            CHECK(turn.pulses[i][ch] == side.pulses[i][ch]);
            CHECK(turn_bwd.angles[i][ch] == side.angles[i][ch]);
            CHECK(neg_fwd.angles[i][ch] == bwd.angles[i][ch]);
            CHECK(neg_bwd.angles[i][ch] == fwd.angles[i][ch]);
        }
    }
}

TEST_CASE("100/50: the right legs step as the gait with half its stride, the left legs and the back as the gait") {
    const proto::GaitWire g = proto::paper_active_gait_wire();
    proto::GaitWire half = g;
    half.stride_cmm = static_cast<uint16_t>(g.stride_cmm / 2);
    const Run full = steered_trial(g, 100, 100, 1);
    const Run halved = steered_trial(half, 100, 100, 1);
    const Run curve = steered_trial(g, 100, 50, 1);
    // Within 0.002 rad (the half stride's own rounding in Q8 mm, through the IK); the full and
    // half strides differ by far more.
    constexpr int32_t kTol = 130;  // Q16 rad
    int32_t full_vs_half = 0;
    for (size_t i = 0; i < full.angles.size(); ++i) {
        CAPTURE(i);
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
            CAPTURE(int(ch));
            if (is_right(ch)) {
                CHECK(std::abs(curve.angles[i][ch] - halved.angles[i][ch]) <= kTol);
                full_vs_half = std::max(full_vs_half, std::abs(full.angles[i][ch] - halved.angles[i][ch]));
            } else {
                CHECK(curve.angles[i][ch] == full.angles[i][ch]);
            }
        }
    }
    CHECK(full_vs_half > 20 * kTol);
}

TEST_CASE("steering changed during a trial: no commanded joint angle steps further than the gait's own steps") {
    const proto::GaitWire g = proto::paper_active_gait_wire();
    // The gait's own largest step per channel, forward and backward (both are what a side plays
    // at the ends of a change).
    const Angles f = max_step(steered_trial(g, 100, 100, 1, 4000).angles);
    const Angles r = max_step(steered_trial(g, 100, 100, -1, 4000).angles);
    // The same commands as steered_trial's, so that its frames are the same instants of the gait.
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    REQUIRE(is_ack(b.cmd(g)));
    REQUIRE(is_ack(b.cmd(proto::SteeringWire{100, 100})));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
    // Full reversals at arbitrary instants of the cycle (one while the last slew still runs),
    // a turn in place, a curve, and back.
    struct Change {
        double at_ms;
        int8_t left, right;
    };
    const Change changes[] = {{610, 100, -100}, {1630, -100, -100}, {2170, 100, 100},
                              {2900, 100, 40},  {3380, -100, 100},  {3950, 100, 100}};
    std::vector<Angles> v;
    double t = 0;
    size_t next = 0;
    while (t < 5000) {
        if (next < std::size(changes) && t >= changes[next].at_ms) {
            REQUIRE(is_ack(b.cmd(proto::SteeringWire{changes[next].left, changes[next].right})));
            ++next;
        }
        b.advance_ms(10);
        t += 10;
        v.push_back(targets(b));
    }
    REQUIRE(state(b) == u8(State::running_trial));
    const Angles s = max_step(v);
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        CAPTURE(int(ch));
        CAPTURE(f[ch]);
        CAPTURE(r[ch]);
        CHECK(s[ch] <= std::max(f[ch], r[ch]));
    }
}

TEST_CASE("steering changed during a trial is in force on every leg within one gait cycle") {
    const proto::GaitWire g = proto::paper_active_gait_wire();  // T = 790 ms
    constexpr double kAt = 610;
    // The same commands at the same times on every board: straight boards get 100/100 again.
    const Run fwd = steered_trial(g, 100, 100, 1, 2500, kAt);
    const Run bwd = steered_trial(g, 100, 100, -1, 2500, kAt);
    const Run turn = steered_trial(g, 100, 100, 1, 2500, kAt, {100, -100});
    const Run back_turn = steered_trial(g, 100, 100, -1, 2500, kAt, {100, -100});  // right legs forward
    const size_t at = static_cast<size_t>(kAt / 10), settled = static_cast<size_t>((kAt + 790 + 20) / 10);
    int right_moved_before_settled = 0;
    for (size_t i = 0; i < fwd.angles.size(); ++i) {
        CAPTURE(i);
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
            CAPTURE(int(ch));
            if (i < at || !is_right(ch)) {
                CHECK(turn.angles[i][ch] == fwd.angles[i][ch]);  // unchanged before, and on the left
                CHECK(back_turn.angles[i][ch] == bwd.angles[i][ch]);
            } else if (i >= settled) {
                CHECK(turn.angles[i][ch] == bwd.angles[i][ch]);  // the right side reversed
                CHECK(back_turn.angles[i][ch] == fwd.angles[i][ch]);
            } else {
                right_moved_before_settled += turn.angles[i][ch] == bwd.angles[i][ch];
            }
        }
    }
    CHECK(right_moved_before_settled > 0);  // the legs switch as they pass x_offset, not all at the end
}

TEST_CASE("steer_leg_q takes the new scale only where the foot passes x_offset") {
    LegSteerQ s{256, path_quarter(PhaseQ{true, 0})};
    auto at = [](bool stance, uint32_t p) { return PhaseQ{stance, static_cast<uint16_t>(p)}; };
    CHECK(steer_leg_q(s, at(true, 10000), -256) == 256);  // first half of the stance: kept
    CHECK(steer_leg_q(s, at(true, 32767), -256) == 256);
    CHECK(steer_leg_q(s, at(true, 32768), -256) == -256);  // dx = 0 crossed: taken
    CHECK(steer_leg_q(s, at(false, 100), 128) == -256);    // lift-off (dx = -L/2 on both sides): kept
    CHECK(steer_leg_q(s, at(false, 30000), 128) == -256);
    CHECK(steer_leg_q(s, at(false, 40000), 128) == 128);  // the middle of the swing: taken
    CHECK(steer_leg_q(s, at(true, 100), 0) == 128);       // touch-down: kept
    // A frame that skips a quarter (no sign change seen between two frames) takes nothing.
    CHECK(steer_leg_q(s, at(false, 40000), 0) == 128);
    CHECK(steer_leg_q(s, at(true, 40000), 0) == 128);
    CHECK(steer_leg_q(s, at(false, 1000), 0) == 128);
    CHECK(steer_leg_q(s, at(false, 33000), 0) == 0);
    CHECK(path_quarter(at(true, 0)) == 0);
    CHECK(path_quarter(at(true, 65535)) == 1);
    CHECK(path_quarter(at(false, 0)) == 2);
    CHECK(path_quarter(at(false, 65535)) == 3);
}

TEST_CASE("SET_STEERING refuses a scale outside -100..100, naming the field, and keeps the steering in force") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    struct Case {
        int8_t left, right;
        uint8_t param;
    };
    for (const Case& c : {Case{101, 0, 0}, Case{-101, 0, 0}, Case{0, 101, 1}, Case{100, -101, 1}, Case{-128, 127, 0},
                          Case{127, 0, 0}}) {
        CAPTURE(int(c.left));
        CAPTURE(int(c.right));
        const proto::Frame r = b.cmd(proto::SteeringWire{c.left, c.right});
        REQUIRE(r.type == proto::kNack);
        CHECK(nack_of(r).acked_type == proto::kSetSteering);
        CHECK(nack_of(r).code == kBadParameter);
        CHECK(nack_of(r).param_index == c.param);
    }
    for (const Case& c : {Case{100, 100, 0}, Case{-100, -100, 0}, Case{0, 0, 0}, Case{100, -100, 0}})
        CHECK(is_ack(b.cmd(proto::SteeringWire{c.left, c.right})));
    // A payload of the wrong length.
    proto::Frame f{};
    f.type = proto::kSetSteering;
    f.len = 3;
    const proto::Frame r = b.request(f);
    REQUIRE(r.type == proto::kNack);
    CHECK(nack_of(r).code == static_cast<uint8_t>(proto::NackCode::bad_length));
}

TEST_CASE("a refused SET_STEERING keeps the steering in force for the trial") {
    // Three boards with the same command timing (every SET_STEERING pair: an ACK, then a NACK):
    // 100/-100 then 101/0 (refused) turns as 100/-100 then -101/5 (refused) does, and unlike
    // 100/100 then 101/0: the refused values were neither taken nor clamped.
    auto run = [](int8_t l, int8_t r, int8_t bad_l, int8_t bad_r) {
        Board b;
        REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
        REQUIRE(is_ack(b.cmd(proto::paper_active_gait_wire())));
        REQUIRE(is_ack(b.cmd(proto::SteeringWire{l, r})));
        REQUIRE(b.cmd(proto::SteeringWire{bad_l, bad_r}).type == proto::kNack);
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{5, 1})));
        std::vector<Angles> v;
        for (int i = 0; i < 150; ++i) {
            b.advance_ms(10);
            v.push_back(targets(b));
        }
        return v;
    };
    const auto turn = run(100, -100, 101, 0);
    const auto turn_ref = run(100, -100, -101, 5);
    const auto straight = run(100, 100, 101, 0);
    int differ = 0;
    for (size_t i = 0; i < turn.size(); ++i) {
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) CHECK(turn[i][ch] == turn_ref[i][ch]);
        differ += turn[i][4] != straight[i][4];
    }
    CHECK(differ > 100);
}

TEST_CASE("the steering holds until the trial ends: the next trial walks the gait as it is") {
    const proto::GaitWire g = proto::paper_active_gait_wire();
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    REQUIRE(is_ack(b.cmd(g)));
    REQUIRE(is_ack(b.cmd(proto::SteeringWire{100, -100})));
    // Set in idle, kept through HOLD_POSE and STOP, played by the trial.
    REQUIRE(is_ack(b.cmd(standing_feet())));
    REQUIRE(is_ack(b.cmd_empty(proto::kStop)));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{1, 1})));
    const size_t from = b.frames.size();
    b.advance_ms(10);
    // The first pose: right legs as the backward gait at t ~ 0 (they differ from the forward one).
    FirmwareConfig fw{};
    default_firmware_config(fw);
    MotionPlanQ plan;
    REQUIRE(prepare_motion_q(g, fw.geometry, plan));
    FiveBarSolverQ ik;
    auto pose_at = [&](uint16_t cyc, uint8_t leg, int8_t dir) {
        int32_t fr = 0, re = 0;
        REQUIRE(leg_pose_q(plan, ik, leg_geometry(fw.geometry), leg, cyc, dir, fr, re) == IkStatus::ok);
        return fr;
    };
    // START_TRIAL's own pose (t = 0) until the first frame of the trial replaces it: compare on
    // a leg whose t = 0 pose differs between the directions.
    const int32_t right_now = targets(b)[4];
    CHECK(std::abs(right_now - pose_at(0, 2, -1)) < std::abs(right_now - pose_at(0, 2, 1)));
    for (double t = 0; t < 3000 && b.of_type(proto::kTrialDone, from).empty(); t += 10) b.advance_ms(10);
    REQUIRE(b.of_type(proto::kTrialDone, from).size() == 1);
    // Trial two: no SET_STEERING in between, straight.
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{1, 1})));
    b.advance_ms(10);
    const int32_t right_then = targets(b)[4];
    CHECK(std::abs(right_then - pose_at(0, 2, 1)) < std::abs(right_then - pose_at(0, 2, -1)));
}

TEST_CASE("LIMP from every state: a trial ends released, every pulse goes off, idle, and a fault stays") {
    const proto::GaitWire g = proto::paper_active_gait_wire();
    auto all_off = [](Board& b) {
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
            CAPTURE(int(ch));
            CHECK(b.board.firmware()->servo_pulse_us(ch) == 0);
            CHECK(b.board.servos().commanded_us(ch) == 0);
        }
    };
    auto any_on = [](Board& b) {
        bool on = false;
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) on |= b.board.servos().commanded_us(ch) != 0;
        return on;
    };
    SUBCASE("running_trial") {
        Board b;
        REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
        REQUIRE(is_ack(b.cmd(g)));
        REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
        b.advance_ms(500);
        REQUIRE(any_on(b));
        const size_t from = b.frames.size();
        const proto::Frame ack = b.cmd_empty(proto::kLimp);
        REQUIRE(is_ack(ack));
        // TRIAL_DONE released, before the LIMP's ACK.
        size_t done_at = 0, ack_at = 0;
        for (size_t i = from; i < b.frames.size(); ++i) {
            if (b.frames[i].type == proto::kTrialDone) done_at = i;
            if (b.frames[i].type == proto::kAck && b.frames[i].seq == ack.seq) ack_at = i;
        }
        REQUIRE(done_at != 0);
        CHECK(done_at < ack_at);
        proto::TrialDoneWire t{};
        REQUIRE(proto::decode(b.frames[done_at], t));
        CHECK(t.end_reason == static_cast<uint8_t>(proto::EndReason::released));
        CHECK(uint32_t(t.duration_ms) >= 500);
        CHECK(state(b) == u8(State::idle));
        all_off(b);
        b.advance_ms(200);  // and they stay off (no safe pose)
        all_off(b);
        CHECK(b.of_type(proto::kTrialDone, from).size() == 1);
    }
    SUBCASE("holding_pose") {
        Board b;
        REQUIRE(is_ack(b.cmd(standing_feet())));
        b.advance_ms(100);
        REQUIRE(any_on(b));
        const size_t from = b.frames.size();
        REQUIRE(is_ack(b.cmd_empty(proto::kLimp)));
        CHECK(state(b) == u8(State::idle));
        all_off(b);
        b.advance_ms(100);
        all_off(b);
        CHECK(b.of_type(proto::kTrialDone, from).empty());
    }
    SUBCASE("idle") {
        Board b;
        REQUIRE(state(b) == u8(State::idle));
        REQUIRE(is_ack(b.cmd_empty(proto::kLimp)));
        CHECK(state(b) == u8(State::idle));
        all_off(b);
        // A limp board stands up again directly at a HOLD_POSE.
        REQUIRE(is_ack(b.cmd(standing_feet())));
        b.advance_ms(40);
        CHECK(any_on(b));
    }
    SUBCASE("fault") {
        Board b;
        REQUIRE(is_ack(b.cmd(standing_feet())));
        b.board.ina219().set_current_source([](uint64_t) { return 3200.0f; });
        b.advance_ms(300);
        b.board.ina219().set_current_source([](uint64_t) { return 200.0f; });
        REQUIRE(state(b) == u8(State::fault));
        REQUIRE(is_ack(b.cmd_empty(proto::kLimp)));
        CHECK(state(b) == u8(State::fault));
        all_off(b);
    }
}

TEST_CASE("a retransmitted LIMP is answered again and not run again") {
    Board b;
    REQUIRE(is_ack(b.cmd(proto::LinkConfigWire{10000, 0})));
    REQUIRE(is_ack(b.cmd(proto::paper_active_gait_wire())));
    REQUIRE(is_ack(b.cmd(proto::StartTrialWire{20, 1})));
    b.advance_ms(200);
    proto::Frame limp{};
    REQUIRE(proto::encode(proto::Limp{}, limp, 0));
    const size_t from = b.frames.size();
    const proto::Frame first = b.request(limp, uint8_t{77});
    const proto::Frame again = b.request(limp, uint8_t{77});
    CHECK(is_ack(first));
    CHECK(is_ack(again));
    CHECK(b.of_type(proto::kTrialDone, from).size() == 1);
}
