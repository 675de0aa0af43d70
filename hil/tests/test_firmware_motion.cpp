// HIL motion tests of the real firmware image: the pulse trains of a trial against the host-built
// firmware's prediction, the failsafe, and the hard servo limits under hostile commands.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "protocol/paper_gaits.h"
#include "firmware_predictor.h"
#include "hil_board.h"
#include "link/client.h"

using namespace gl;
using namespace gl::hil::test;
using namespace std::chrono_literals;

namespace {

struct SimRig {
    std::unique_ptr<SimulatedBoard> sim;
    std::unique_ptr<link::Client> client;
    SimRig() {
        BoardConfig c;
        c.elf = GAITLAB_AVR_FW_ELF;
        sim = std::make_unique<SimulatedBoard>(c);
        link::ClientOptions o;
        o.port = sim->pty();
        // SET_GAIT validates the whole foot path: ~0.55 s on the chip (and the simulation may run
        // slower than the wall clock on a busy machine).
        o.reply_timeout = std::chrono::milliseconds(1500);
        client = std::make_unique<link::Client>(o);
        client->connect();
    }
    EdgeLog finish() {
        client->disconnect();
        sim->quit();
        return EdgeLog::load(sim->edges_path());
    }
};

bool sim_only() {
    if (real_board_port().empty()) return true;
    MESSAGE("skipped on the real board: the pulse trains are read from the simulated board's pins");
    return false;
}

proto::Frame frame_of(const proto::GaitWire& g, uint8_t seq) {
    proto::Frame f;
    proto::encode(g, f, seq);
    return f;
}

size_t last_tick_before(const std::vector<uint64_t>& ticks, uint64_t cycle) {
    auto it = std::lower_bound(ticks.begin(), ticks.end(), cycle);
    return size_t(it - ticks.begin()) - 1;  // callers make sure one exists
}

// The trial's servo frames as the pulses show them, each with the tick whose widths it carries:
// the last one that had handed its schedule over before the frame's swap. The hand-over is the
// last store of publish(), which runs inside the tick pin's high time, so it shortly precedes
// the tick's pin fall; the swap interrupt is armed kWakeLead (32 us) before the frame's first
// rise. That estimate of the swap is a few us early (the interrupt's entry), and an interrupt
// that preempts a tick between its hand-over and its pin fall delays the fall past the frame's
// first rises: a tick whose fall comes within kSwapGuard after the estimate may have made the
// frame or not, so the frame may carry its widths or its predecessor's (all of them one tick's
// either way). Rare: in 16 trials no tick fell within 80 us after the estimate (many within
// 20 us before it).
struct ServoFrameSeen {
    size_t tick;                                 // index into log.tick_rise
    bool or_next;                                // tick + 1 ended within kSwapGuard after the swap estimate
    std::vector<std::pair<int, double>> pulses;  // channel, width (us)
};

std::vector<ServoFrameSeen> frames_of(const EdgeLog& log) {
    constexpr uint64_t kFrameSpan = 1000 * 16;  // pulses start within 1 ms (the largest shift)
    constexpr uint64_t kSwapGuard = 100 * 16;
    std::vector<std::pair<uint64_t, std::pair<int, double>>> all;
    for (int ch = 0; ch < 9; ++ch)
        for (const Pulse& p : log.pulses[ch]) all.push_back({p.rise_cycle, {ch, p.width_us}});
    std::sort(all.begin(), all.end());
    std::vector<ServoFrameSeen> frames;
    uint64_t first = 0;
    bool have = false;
    for (const auto& [rise, pulse] : all) {
        if (!have || rise - first >= kFrameSpan) {
            first = rise;
            have = true;
            const uint64_t swap = rise - 32 * 16;
            auto f = std::lower_bound(log.tick_fall.begin(), log.tick_fall.end(), swap);
            // No tick had published: no frame to check (the servos were limp until one did).
            if (f == log.tick_fall.begin()) continue;
            ServoFrameSeen fr;
            fr.tick = size_t(f - log.tick_fall.begin()) - 1;
            fr.or_next = f != log.tick_fall.end() && *f - swap <= kSwapGuard;
            frames.push_back(fr);
        }
        if (!frames.empty()) frames.back().pulses.push_back(pulse);
    }
    return frames;
}

// Returns once the simulated board's clock has moved on by ms (16 MHz cycles).
void wait_sim_ms(SimulatedBoard& sim, uint64_t ms) {
    const uint64_t until = sim.stat("cycle") + ms * 16000;
    while (sim.stat("cycle") < until) {
    }
}

// The pulse the firmware's integer servo map gives a joint angle (docs/protocol.md, ServoCalWire),
// before the clamp into the limits.
int64_t doc_pulse(int64_t cdeg, const proto::ServoCalWire& c) {
    const auto q16 = [](int64_t v) {
        const int64_t m = ((((v < 0 ? -v : v) * 47975245) >> 21) + 1) >> 1;
        return v < 0 ? -m : m;
    };
    const int64_t d = q16(cdeg) - q16(c.zero_cdeg);
    const int64_t off = ((d < 0 ? -d : d) * c.scale_dus_per_rad + 327680) / 655360;
    return ((d < 0) != (c.direction < 0)) ? c.centre_us - off : c.centre_us + off;
}

std::array<proto::ServoCalWire, 9> read_cals(link::Client& c) {
    std::array<proto::ServoCalWire, 9> cal{};
    for (uint8_t ch = 0; ch < 9; ++ch) {
        auto body = c.command(proto::ServoIndexWire{ch});
        proto::Reader r(body.data(), body.size());
        REQUIRE(proto::read(r, cal[ch]));
    }
    return cal;
}

}  // namespace

namespace {
struct TrainMatch {
    double best = 1e9;
    size_t compared = 0, within_1us = 0;
    uint32_t start_offset_us = 0;
    unsigned phase = 0;
    bool completed = false;
};

// One trial on a fresh simulated board, fitted against the predictor.
TrainMatch run_and_match_trial() {
    SimRig rig;
    const proto::GaitWire gait = gl::proto::paper_active_gait_wire();
    rig.client->set_gait(gait);
    rig.client->set_keepalive(true);
    rig.client->start_trial(2, 1);
    auto done = wait_trial_done_board(*rig.client, rig.sim.get(), 5000);
    REQUIRE(done.has_value());
    // A trial cut short fails the test: the caller checks `completed`. (The failsafe used to end
    // about one trial in fifteen here: a keep-alive PING lost to the USART receive handler's
    // nested-interrupt race, see usart.cpp.)
    const bool completed = done->end_reason == static_cast<uint8_t>(proto::EndReason::completed);
    if (!completed) MESSAGE("trial ended with reason " << int(done->end_reason) << " instead of completed");
    rig.client->set_keepalive(false);
    wait_board_ms(rig.sim.get(), 300);
    EdgeLog log = rig.finish();

    // The first pulses of the trial (the servos are limp before it).
    uint64_t first_rise = UINT64_MAX;
    for (int ch = 0; ch < 9; ++ch)
        if (!log.pulses[ch].empty()) first_rise = std::min(first_rise, log.pulses[ch].front().rise_cycle);
    REQUIRE(first_rise != UINT64_MAX);
    REQUIRE(log.tick_rise.size() > 150);
    const size_t k0 = last_tick_before(log.tick_rise, first_rise);  // frame-start tick of that frame
    REQUIRE(k0 >= 1);
    const size_t kb = k0 >= 10 ? k0 - 10 : 0;  // earliest tick START_TRIAL can precede
    const std::vector<ServoFrameSeen> frames = frames_of(log);
    // The firmware's clock at tick k: the AVR's micros() is Timer1 at F_CPU/16 from a phase the
    // test cannot see (where TCNT1 started, plus the fixed cycles from the tick's start to its
    // clock read), so it reads (cycle + phase) / 16 for one phase in 0..15. With the right phase
    // the predictor is given exactly the times the firmware used; with phase 0 only, a tick now
    // and then comes 1 us off, which moves a fast servo's pulse across a rounding step often
    // enough to matter (a few pulses a trial).
    auto t_us = [&](size_t k, unsigned phase) { return uint32_t((log.tick_rise[k] + phase) / 16); };
    // Which ticks start a servo frame (the firmware's motion ticks): the frames start every
    // 20 ms (320,000 cycles: Timer1 counts the CPU clock) and the first pulse of a frame rises
    // 3 ms after its start plus a shift of at most 960 us; a frame-start tick rises at most a
    // few ms after its flag, a half-frame tick 10 ms later. Read from the cycles, not from the
    // ticks' parity, which a tick lost to a long command (SET_GAIT) would flip.
    constexpr uint64_t kFrameCycles = 320000, kHalfFrameCycles = kFrameCycles / 2;
    // Up to 1 ms before that frame's start: its frame-start ticks rise 0..9 ms after it (they
    // are at most a few ms late), its half-frame ticks 10..19 ms after it.
    const uint64_t frame_origin = first_rise - 4 * 16000;
    auto frame_tick = [&](size_t k) {
        return (log.tick_rise[k] + 100 * kFrameCycles - frame_origin) % kFrameCycles < kHalfFrameCycles;
    };
    REQUIRE(frame_tick(k0));

    // START_TRIAL reached the board somewhere in the ~100 ms before (ticks are late while the
    // board is busy), at a time s of the same clock: replay the commands into the predictor
    // for candidate (s, phase) and keep the best match.
    const uint32_t s_from = t_us(kb, 0) > 21000 ? t_us(kb, 0) - 20000 : 1;
    auto predict = [&](uint32_t s, unsigned phase) {
        FirmwarePredictor p;
        p.set_time_us(s_from - 1);
        p.command(frame_of(gait, 1));
        std::vector<std::array<uint16_t, 9>> w(log.tick_rise.size());
        bool started = false;
        uint8_t seq = 10;
        for (size_t k = kb; k < log.tick_rise.size(); ++k) {
            const uint32_t t = t_us(k, phase);
            if (!started && s <= t) {
                p.set_time_us(s);
                proto::Frame f;
                proto::encode(proto::StartTrialWire{2, 1}, f, seq++);
                p.command(f);
                started = true;
            }
            p.set_time_us(t);
            proto::Frame ping;
            proto::encode(proto::PingWire{0, {}}, ping, seq++);
            p.command(ping);
            p.tick(frame_tick(k));
            w[k] = p.widths();
        }
        return w;
    };
    struct Fit {
        uint32_t s = 0;
        unsigned phase = 0;
        size_t n = 0, good = 0;  // pulses compared, within 1 us
        double worst = 1e9, sum = 1e18;
        // More pulses within 1 us first; then the smaller total error, which also counts the
        // rounding steps a time error of a few us moves within that 1 us.
        bool better_than(const Fit& o) const { return good != o.good ? good > o.good : sum < o.sum; }
    };
    auto fit = [&](uint32_t s, unsigned phase) {
        const auto w = predict(s, phase);
        Fit f;
        f.s = s;
        f.phase = phase;
        f.worst = 0;
        f.sum = 0;
        for (const ServoFrameSeen& fr : frames) {
            if (fr.tick < kb) continue;
            // The frame against its tick, or (see frames_of) the next one if that fits it better.
            Fit one[2];
            const int options = fr.or_next && fr.tick + 1 < w.size() ? 2 : 1;
            for (int o = 0; o < options; ++o) {
                one[o].worst = 0;
                one[o].sum = 0;
                for (const auto& [ch, width] : fr.pulses) {
                    const double err = std::fabs(width - w[fr.tick + size_t(o)][size_t(ch)]);
                    one[o].worst = std::max(one[o].worst, err);
                    one[o].sum += err;
                    one[o].good += err <= 1.0;
                }
            }
            const Fit& b = options == 2 && one[1].better_than(one[0]) ? one[1] : one[0];
            f.worst = std::max(f.worst, b.worst);
            f.sum += b.sum;
            f.good += b.good;
            f.n += fr.pulses.size();
        }
        return f;
    };
    // Scored by the number of pulses within 1 us, which falls by about one pulse per 3 us on
    // both sides of the true start. The worst error alone is no guide: a pulse or two near a
    // rounding step make it 1.5 us everywhere but within ~10 us of the true start, and the
    // earlier search (by the worst error, 100 us then 5 us steps around the best) kept the
    // first of those ties, up to 350 us off: that was the "1 us defect", ~10 % of the pulses
    // 1 us off in about one trial in three.
    Fit best;
    for (uint32_t s = s_from; s < t_us(k0, 0); s += 50) {  // coarse, 50 us
        const Fit f = fit(s, 0);
        if (f.better_than(best)) best = f;
    }
    const uint32_t coarse = best.s;
    for (uint32_t s = coarse > s_from + 60 ? coarse - 60 : s_from; s <= coarse + 60; ++s) {  // 1 us
        const Fit f = fit(s, 0);
        if (f.better_than(best)) best = f;
    }
    const uint32_t fine = best.s;
    for (uint32_t s = fine > s_from + 4 ? fine - 4 : s_from; s <= fine + 4; ++s)  // and the clock's phase
        for (unsigned phase = 1; phase < 16; ++phase) {
            const Fit f = fit(s, phase);
            if (f.better_than(best)) best = f;
        }
    if (std::getenv("GAITLAB_HIL_DEBUG")) {
        // The pulses off by more than 1 us at the fit, with the tick they were compared against.
        const auto w = predict(best.s, best.phase);
        for (const ServoFrameSeen& fr : frames) {
            if (fr.tick < kb + 1) continue;
            for (const auto& [ch, width] : fr.pulses) {
                if (std::fabs(width - w[fr.tick][size_t(ch)]) <= 1.0) continue;
                std::printf("ch %d tick %zu (cost %llu us%s) avr %.2f pred %u prev %u\n", ch, fr.tick,
                            (unsigned long long)(log.tick_fall[fr.tick] - log.tick_rise[fr.tick]) / 16,
                            fr.or_next ? ", or the next" : "", width, w[fr.tick][size_t(ch)],
                            w[fr.tick - 1][size_t(ch)]);
            }
        }
    }
    TrainMatch m;
    m.completed = completed;
    m.best = best.worst;
    m.compared = best.n;
    m.within_1us = best.good;
    m.start_offset_us = t_us(k0, best.phase) - best.s;
    m.phase = best.phase;
    return m;
}
}  // namespace

TEST_CASE("SET_GAIT and START_TRIAL produce the pulse trains the host-built firmware predicts") {
    if (!sim_only()) return;
    // Every pulse of the trial carries the widths of the tick the firmware published last before
    // its frame (timing within one tick) and matches the prediction within 1 us (the board's
    // edges land within 0.5 us of the commanded width). Two fresh trials, and each must match:
    // they start at different phases of the tick grid, so they sample the gait at different
    // times. No retries: nothing here is expected to fail now and then.
    for (int trial = 1; trial <= 2; ++trial) {
        CAPTURE(trial);
        const TrainMatch m = run_and_match_trial();
        MESSAGE("trial " << trial << ": worst width error " << m.best << " us, " << m.within_1us << " of " << m.compared
                         << " pulses within 1 us; START_TRIAL " << m.start_offset_us
                         << " us before the first pulse frame's tick, clock phase " << m.phase);
        CHECK(m.completed);
        CHECK(m.compared >= 9 * 80);  // 2 x 790 ms of trial + the settle, one pulse per 20 ms frame
        CHECK(m.within_1us == m.compared);
        CHECK(m.best <= 1.0);
    }
}

TEST_CASE("the failsafe ends a trial and holds the servos still when the host goes silent") {
    if (!sim_only()) return;
    SimRig rig;
    rig.client->set_gait(gl::proto::paper_active_gait_wire());
    rig.client->set_link_config(300, 0);  // failsafe 300 ms, no telemetry
    rig.client->start_trial(20, 1);       // would run 15.8 s
    // Silence: no keepalive, no commands.
    auto done = wait_trial_done_board(*rig.client, rig.sim.get(), 3000);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::failsafe));
    CHECK(uint32_t(done->duration_ms) >= 300);
    CHECK(uint32_t(done->duration_ms) <= 300 + 2 * 10 + 5);  // detected within one tick (plus the ack's own time)
    bool event = false;
    for (const auto& e : rig.client->take_events())
        event = event || e.code == static_cast<uint8_t>(proto::EventCode::failsafe);
    CHECK(event);
    wait_board_ms(rig.sim.get(), 1500);  // the slew limiter brings the legs to the standing pose
    EdgeLog log = rig.finish();
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        const auto& p = log.pulses[ch];
        REQUIRE(p.size() > 30);
        // The last 20 frames (0.4 s): one constant width per servo, within the measurement's 0.5 us.
        double lo = 1e9, hi = 0;
        for (size_t i = p.size() - 20; i < p.size(); ++i) {
            lo = std::min(lo, p[i].width_us);
            hi = std::max(hi, p[i].width_us);
        }
        CHECK(hi - lo <= 1.0);
    }
}

TEST_CASE("random and out-of-range commands never produce a pulse outside the calibrated limits") {
    if (!sim_only()) return;
    SimRig rig;
    auto cal = read_cals(*rig.client);
    std::mt19937 rng(20240611);
    auto rnd16 = [&] { return static_cast<int16_t>(rng() & 0xFFFF); };
    int nacked = 0;
    auto attempt = [&](auto&& fn) {
        try {
            fn();
        } catch (const link::NackError&) {
            ++nacked;
        }
    };
    // Joint angles far outside every servo's range: refused (HOLD_POSE never clamps).
    for (int16_t a : {int16_t(-32768), int16_t(-18000), int16_t(18000), int16_t(32767)}) {
        proto::HoldPoseWire hp{};
        hp.mode = proto::kHoldServoAngles;
        for (uint8_t ch = 0; ch < 9; ++ch) hp.value[ch] = a;
        CHECK_THROWS_AS(rig.client->hold_pose(hp), link::NackError);
    }
    // Every servo at the last angle on each side that its limits take: held, pulses at the limits.
    for (int side : {1, -1}) {
        proto::HoldPoseWire hp{};
        hp.mode = proto::kHoldServoAngles;
        for (uint8_t ch = 0; ch < 9; ++ch) {
            int32_t a = cal[ch].zero_cdeg;
            const int64_t limit = side > 0 ? cal[ch].max_us : cal[ch].min_us;
            const int step = side * cal[ch].direction;  // the way the pulse moves towards that limit
            while (std::abs(a + step) <= 32767 && side * (doc_pulse(a + step, cal[ch]) - limit) <= 0) a += step;
            hp.value[ch] = static_cast<int16_t>(a);
        }
        rig.client->hold_pose(hp);
        wait_sim_ms(*rig.sim, 400);
    }
    // Random poses in both modes, random gaits, out-of-range calibrations.
    for (int i = 0; i < 25; ++i) {
        proto::HoldPoseWire hp{};
        hp.mode = static_cast<uint8_t>(rng() % 3);
        for (uint8_t ch = 0; ch < 9; ++ch) hp.value[ch] = rnd16();
        attempt([&] { rig.client->hold_pose(hp); });
        proto::GaitWire g{};
        g.period_ms = static_cast<uint16_t>(rng() % 6000);
        for (int j = 0; j < 5; ++j) {
            g.phase[j] = static_cast<uint16_t>(rng() % 12000);
            g.duty[j] = static_cast<uint16_t>(rng() % 12000);
        }
        g.stride_cmm = static_cast<uint16_t>(rng() % 8000);
        attempt([&] { rig.client->set_gait(g); });
        proto::ServoCalWire c = cal[rng() % 9];
        c.min_us = static_cast<uint16_t>(rng() % 500);  // below the 500 us hardware floor
        c.max_us = static_cast<uint16_t>(2500 + rng() % 4000);
        attempt([&] { rig.client->command(c); });
        wait_sim_ms(*rig.sim, 20);
    }
    CHECK(nacked >= 25);
    // A real trial on top, then let it settle.
    rig.client->set_gait(gl::proto::paper_active_gait_wire());
    rig.client->set_keepalive(true);
    attempt([&] { rig.client->start_trial(1, -1); });
    wait_trial_done_board(*rig.client, rig.sim.get(), 3000);
    rig.client->set_keepalive(false);
    auto after = read_cals(*rig.client);
    EdgeLog log = rig.finish();
    size_t pulses = 0;
    for (int ch = 0; ch < 9; ++ch) {
        CAPTURE(ch);
        CHECK(uint16_t(after[ch].min_us) == uint16_t(cal[ch].min_us));  // the bad calibrations were refused
        CHECK(uint16_t(after[ch].max_us) == uint16_t(cal[ch].max_us));
        for (const Pulse& p : log.pulses[ch]) {
            ++pulses;
            CHECK(p.width_us >= cal[ch].min_us - 0.5);
            CHECK(p.width_us <= cal[ch].max_us + 0.5);
        }
    }
    CHECK(pulses > 9 * 100);
}
