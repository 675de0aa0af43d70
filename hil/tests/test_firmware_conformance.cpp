// docs/protocol.md on the AVR image itself, where the behaviour depends on the target: STOP
// from a held pose really turns the ATmega328P's pulses off, HOLD_POSE's limit decision (the
// integer servo map on the chip) is exact to the microsecond, and a resent command is not
// executed twice. Frames go over the board's pty with the seq each test chooses (the host's
// link client picks its own); waits are in simulated time (the board's cycle counter).
#include <doctest/doctest.h>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "hil_board.h"
#include "frame_helpers.h"
#include "protocol/frame.h"
#include "protocol/messages.h"
#include "protocol/paper_gaits.h"

using namespace gl;
using namespace gl::proto::testing;
using namespace gl::hil::test;
using namespace std::chrono;

namespace {

constexpr uint64_t kCyclesPerMs = 16000;  // 16 MHz
constexpr uint8_t kIdle = static_cast<uint8_t>(proto::DeviceState::idle);
constexpr uint8_t kHolding = static_cast<uint8_t>(proto::DeviceState::holding_pose);
constexpr uint8_t kRunning = static_cast<uint8_t>(proto::DeviceState::running_trial);

// The simulated board and raw frames on its serial port.
struct RawRig {
    std::unique_ptr<SimulatedBoard> sim;
    int fd = -1;
    proto::FrameDecoder decoder;
    std::vector<proto::Frame> frames;  // every frame the board sent, in order

    RawRig() {
        BoardConfig c;
        c.elf = GAITLAB_AVR_FW_ELF;
        sim = std::make_unique<SimulatedBoard>(c);
        fd = ::open(sim->pty().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
        REQUIRE(fd >= 0);
        termios t{};
        tcgetattr(fd, &t);
        cfmakeraw(&t);
        tcsetattr(fd, TCSANOW, &t);
        // The handshake a client does: HELLO_REQUEST until the booted firmware answers (bytes sent
        // while it boots are not received), resent as the identical frame.
        const proto::Frame hello = empty(proto::kHelloRequest);
        bool answered = false;
        for (int attempt = 0; attempt < 10 && !answered; ++attempt) {
            send(hello, 0);
            answered = wait_frame([](const proto::Frame& x) { return x.type == proto::kAck && x.seq == 0; }, nullptr,
                                  milliseconds(1000));
        }
        REQUIRE_MESSAGE(answered, "the simulated board never answered HELLO_REQUEST");
        // No failsafe to race, no telemetry in the way.
        REQUIRE(is_ack(request(encoded(proto::LinkConfigWire{10000, 0}), 1)));
    }
    ~RawRig() {
        if (fd >= 0) ::close(fd);
    }

    void send(proto::Frame f, uint8_t seq) {
        f.seq = seq;
        uint8_t buf[proto::kMaxEncodedFrame + 1] = {0};  // a 0x00 first flushes the receiver
        const size_t n = proto::encode_frame(f, buf + 1, sizeof buf - 1);
        REQUIRE(n > 0);
        size_t off = 0;
        while (off < n + 1) {
            const ssize_t w = ::write(fd, buf + off, n + 1 - off);
            if (w > 0) off += size_t(w);
            else REQUIRE(errno == EAGAIN);
        }
    }
    // Decodes the board's bytes until a new frame satisfies pred; false after timeout (wall
    // clock: the board runs in real time and a reply comes within a few simulated ms, SET_GAIT's
    // validation within ~0.55 s). Bytes after that frame stay queued for the next call.
    bool wait_frame(const std::function<bool(const proto::Frame&)>& pred, proto::Frame* out,
                    milliseconds timeout = milliseconds(5000)) {
        const auto deadline = steady_clock::now() + timeout;
        for (;;) {
            while (!rx_.empty()) {
                const uint8_t b = rx_.front();
                rx_.pop_front();
                proto::Frame f;
                if (decoder.push(b, f) != proto::FrameDecoder::Result::frame) continue;
                frames.push_back(f);
                if (pred(f)) {
                    if (out) *out = f;
                    return true;
                }
            }
            const auto left = duration_cast<milliseconds>(deadline - steady_clock::now()).count();
            if (left <= 0) return false;
            pollfd pfd{fd, POLLIN, 0};
            if (::poll(&pfd, 1, int(left)) <= 0) continue;
            uint8_t b[256];
            const ssize_t n = ::read(fd, b, sizeof b);
            if (n > 0) rx_.insert(rx_.end(), b, b + n);
        }
    }
    proto::Frame request(const proto::Frame& f, uint8_t seq) {
        send(f, seq);
        proto::Frame r{};
        const bool got = wait_frame(
            [seq](const proto::Frame& x) { return (x.type == proto::kAck || x.type == proto::kNack) && x.seq == seq; },
            &r);
        REQUIRE_MESSAGE(got, "no reply to " << proto::type_name(f.type) << " seq " << int(seq));
        return r;
    }
    uint8_t state(uint8_t seq) {
        proto::StatusWire s{};
        REQUIRE(proto::decode_ack(request(empty(proto::kGetStatus), seq), s));
        return s.state;
    }
    uint64_t cycle() { return sim->stat("cycle"); }
    // Returns once the board's simulated clock has moved on by ms.
    uint64_t wait_sim_ms(uint64_t ms) {
        const uint64_t until = cycle() + ms * kCyclesPerMs;
        uint64_t now;
        while ((now = cycle()) < until) {
        }
        return now;
    }
    size_t count(uint8_t type) const {
        size_t n = 0;
        for (const proto::Frame& f : frames) n += f.type == type;
        return n;
    }
    EdgeLog finish() {
        ::close(fd);
        fd = -1;
        sim->quit();
        return EdgeLog::load(sim->edges_path());
    }

private:
    std::deque<uint8_t> rx_;
};

bool sim_only() {
    if (real_board_port().empty()) return true;
    MESSAGE("skipped on the real board: reads the simulated board's pins");
    return false;
}

}  // namespace

TEST_CASE("the AVR image: HOLD_POSE takes a pulse at a limit and refuses one past it, STOP turns the pulses off") {
    if (!sim_only()) return;
    RawRig rig;
    // The back servo (default calibration: centre 1500, zero 0, 636.6 us/rad, max 2400):
    // 81.04 deg is 2400 us exactly, 81.05 deg would be 2401 us.
    REQUIRE(is_ack(rig.request(encoded(standing_angles(8104)), 2)));
    const proto::Frame past = rig.request(encoded(standing_angles(8105)), 3);
    REQUIRE(past.type == proto::kNack);
    proto::NackWire n{};
    REQUIRE(proto::decode(past, n));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::bad_parameter));
    CHECK(n.param_index == 9);
    const uint64_t held_from = rig.wait_sim_ms(300);
    const uint64_t held_to = rig.wait_sim_ms(200);
    CHECK(rig.state(4) == kHolding);
    REQUIRE(is_ack(rig.request(empty(proto::kStop), 5)));
    const uint64_t stopped = rig.cycle();
    CHECK(rig.state(6) == kIdle);
    const uint64_t end = rig.wait_sim_ms(300);
    EdgeLog log = rig.finish();
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        // Held: a pulse every 20 ms frame, the back at its limit exactly (the widths are measured
        // to the 1/16 us cycle; the timer's edges land within half a microsecond).
        const auto held = log.window(ch, held_from, held_to);
        CHECK(held.size() >= 9);
        if (ch == 8)
            for (const Pulse& p : held) CHECK(std::abs(p.width_us - 2400.0) <= 0.5);
        // Released: from one servo frame after the STOP's ACK on, no pulse at all.
        CHECK(log.window(ch, stopped + 20 * kCyclesPerMs, end).empty());
    }
}

TEST_CASE("the AVR image: a resent STOP and a resent START_TRIAL are answered again, not executed twice") {
    if (!sim_only()) return;
    RawRig rig;
    REQUIRE(is_ack(rig.request(encoded(gl::proto::paper_active_gait_wire()), 2)));
    const proto::Frame start = encoded(proto::StartTrialWire{20, 1});
    const proto::Frame started = rig.request(start, 3);
    REQUIRE(is_ack(started));
    rig.wait_sim_ms(200);
    // Run again, START_TRIAL would be NACKed wrong_state (a trial runs).
    CHECK(same_frame(rig.request(start, 3), started));
    CHECK(rig.state(4) == kRunning);
    const proto::Frame stop = empty(proto::kStop);
    const proto::Frame stopped = rig.request(stop, 5);
    REQUIRE(is_ack(stopped));
    CHECK(rig.count(proto::kTrialDone) == 1);
    // Run again, this STOP would release the standing pose.
    CHECK(same_frame(rig.request(stop, 5), stopped));
    const uint64_t resent = rig.cycle();
    CHECK(rig.state(6) == kHolding);
    const uint64_t end = rig.wait_sim_ms(300);
    CHECK(rig.count(proto::kTrialDone) == 1);
    // The same STOP under a new seq is a new command: released.
    REQUIRE(is_ack(rig.request(stop, 7)));
    CHECK(rig.state(8) == kIdle);
    EdgeLog log = rig.finish();
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        CHECK(log.window(ch, resent + 20 * kCyclesPerMs, end).size() >= 10);  // still standing
    }
}

namespace {

// All legs in phase (phi 0, psi 0.6), T = 400 ms, L = 30 mm, a flat back: with the default
// calibration (every leg's zeros at the standing pose) the four legs' pulses are alike.
proto::GaitWire in_phase_gait() {
    proto::GaitWire g{};
    g.period_ms = 400;
    for (int i = 0; i < 5; ++i) g.duty[i] = i < 4 ? 6000 : 0;
    g.stride_cmm = 3000;
    return g;
}

// The servo frames in [from, to): for each 20 ms frame the widths of channels 0..7 (legs), from
// the edge log (a frame's pulses rise within 1 ms of each other).
std::vector<std::array<double, 8>> leg_frames(const EdgeLog& log, uint64_t from, uint64_t to) {
    std::vector<std::array<double, 8>> v;
    const auto first = log.window(0, from, to);
    for (const Pulse& p : first) {
        std::array<double, 8> w{};
        bool whole = true;
        for (int ch = 0; ch < 8; ++ch) {
            const auto same = log.window(ch, p.rise_cycle - 2 * kCyclesPerMs, p.rise_cycle + 2 * kCyclesPerMs);
            if (same.size() != 1) whole = false;
            else w[size_t(ch)] = same.front().width_us;
        }
        if (whole) v.push_back(w);
    }
    return v;
}

// Every foot at the standing point (x_offset 0, y -80 mm), the back flat.
proto::HoldPoseWire standing_feet() {
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        proto::hold_foot_x(p, leg) = 0;
        proto::hold_foot_y(p, leg) = -8000;
    }
    return p;
}

// Frames in which a side's four channels (first_ch .. first_ch + 3) all sit at the standing
// pose's widths (within the edges' half microsecond): a side whose feet stand at x_offset.
int standing_frames(const std::vector<std::array<double, 8>>& v, const std::array<double, 8>& standing, int first_ch) {
    int n = 0;
    for (const auto& w : v) {
        bool at = true;
        for (int c = first_ch; c < first_ch + 4; ++c) at &= std::fabs(w[size_t(c)] - standing[size_t(c)]) <= 0.5;
        n += at;
    }
    return n;
}

}  // namespace

TEST_CASE("the AVR image: SET_STEERING 100/0 keeps the right feet at x_offset through their stance, from mid-trial") {
    if (!sim_only()) return;
    RawRig rig;
    REQUIRE(is_ack(rig.request(encoded(in_phase_gait()), 2)));
    // The standing pose's widths first (the trial then starts from it at the slew limit).
    REQUIRE(is_ack(rig.request(encoded(standing_feet()), 20)));
    const uint64_t stand_from = rig.wait_sim_ms(100);
    const uint64_t stand_to = rig.wait_sim_ms(100);
    REQUIRE(is_ack(rig.request(encoded(proto::StartTrialWire{12, 1}), 3)));
    const uint64_t straight_from = rig.wait_sim_ms(100);
    const uint64_t straight_to = rig.wait_sim_ms(1600);  // 4 cycles
    REQUIRE(is_ack(rig.request(encoded(proto::SteeringWire{100, 0}), 4)));
    const uint64_t steered_from = rig.wait_sim_ms(500);  // within a cycle every leg has the new scale
    const uint64_t steered_to = rig.wait_sim_ms(1600);
    CHECK(rig.state(5) == kRunning);
    // Out of range: refused, naming the right side's field.
    const proto::Frame bad = rig.request(encoded(proto::SteeringWire{100, -101}), 6);
    REQUIRE(bad.type == proto::kNack);
    proto::NackWire n{};
    REQUIRE(proto::decode(bad, n));
    CHECK(n.code == static_cast<uint8_t>(proto::NackCode::bad_parameter));
    CHECK(n.param_index == 1);
    EdgeLog log = rig.finish();
    const auto stand = leg_frames(log, stand_from, stand_to);
    REQUIRE(stand.size() >= 4);
    const std::array<double, 8> standing = stand.back();
    const auto straight = leg_frames(log, straight_from, straight_to);
    const auto steered = leg_frames(log, steered_from, steered_to);
    REQUIRE(straight.size() >= 75);
    REQUIRE(steered.size() >= 75);
    // Unsteered: the two sides' pulses are alike in every frame, and a foot in stance travels
    // (it passes the standing point at mid-stance: a frame lands that close once a cycle at most).
    for (const auto& w : straight)
        for (int c = 0; c < 4; ++c) CHECK(std::fabs(w[size_t(c)] - w[size_t(c + 4)]) <= 1.0);
    CHECK(standing_frames(straight, standing, 4) <= 4);
    // 100/0: the right feet stand at the standing point through each stance (60 % of the cycle,
    // less the slew limiter's frame or two after touch-down), the left ones still walk.
    const int right = standing_frames(steered, standing, 4);
    CHECK(right >= int(steered.size()) * 45 / 100);
    CHECK(standing_frames(steered, standing, 0) <= 4);
    MESSAGE("100/0: right side at the standing pose in " << right << " of " << steered.size() << " frames");
}

TEST_CASE("the AVR image: LIMP ends a trial (TRIAL_DONE released) and turns every pulse off, a held pose too") {
    if (!sim_only()) return;
    RawRig rig;
    REQUIRE(is_ack(rig.request(encoded(in_phase_gait()), 2)));
    REQUIRE(is_ack(rig.request(encoded(proto::StartTrialWire{20, 1}), 3)));
    const uint64_t walking_from = rig.wait_sim_ms(200);
    const uint64_t walking_to = rig.wait_sim_ms(200);
    REQUIRE(is_ack(rig.request(empty(proto::kLimp), 4)));
    const uint64_t limp1 = rig.cycle();
    REQUIRE(rig.count(proto::kTrialDone) == 1);
    proto::TrialDoneWire done{};
    for (const proto::Frame& f : rig.frames)
        if (f.type == proto::kTrialDone) REQUIRE(proto::decode(f, done));
    CHECK(done.end_reason == static_cast<uint8_t>(proto::EndReason::released));
    CHECK(rig.state(5) == kIdle);
    const uint64_t limp1_end = rig.wait_sim_ms(300);
    // A held pose: LIMP releases it in one command.
    REQUIRE(is_ack(rig.request(encoded(standing_angles(0)), 6)));
    const uint64_t held_from = rig.wait_sim_ms(100);
    const uint64_t held_to = rig.wait_sim_ms(200);
    REQUIRE(is_ack(rig.request(empty(proto::kLimp), 7)));
    const uint64_t limp2 = rig.cycle();
    CHECK(rig.state(8) == kIdle);
    const uint64_t end = rig.wait_sim_ms(300);
    EdgeLog log = rig.finish();
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        CHECK(log.window(ch, walking_from, walking_to).size() >= 9);
        CHECK(log.window(ch, held_from, held_to).size() >= 9);
        // From one servo frame after each LIMP's ACK on, no pulse at all.
        CHECK(log.window(ch, limp1 + 20 * kCyclesPerMs, limp1_end).empty());
        CHECK(log.window(ch, limp2 + 20 * kCyclesPerMs, end).empty());
    }
}
