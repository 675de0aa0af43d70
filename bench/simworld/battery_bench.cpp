// battery_bench [--mah M] [--max-min MIN] [--seed N]
// How long a 4 x AA NiMH pack of M mAh (SimFaultOptions::battery) lasts under the main job's
// gaits: the first generation's six named gaits (walk, rack, amble, canter, trot, gallop), 3
// repeats of 7 cycles each, alternating direction, the robot carried back after every trial,
// 0.5 s standing before each. Runs until the firmware's low-battery EVENT (or MIN minutes of
// board time) and prints the board time, the EVENT's bus voltage, the charge used, the state of
// charge, and every 5 minutes the mean current and the bus voltage seen in TELEMETRY.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>

#include "config/named_gaits.h"
#include "link/client.h"
#include "simworld/sim_world.h"

using namespace gl;
using namespace std::chrono_literals;

namespace {

proto::HoldPoseWire standing(const RobotConfig& r) {
    proto::HoldPoseWire h{};
    h.mode = proto::kHoldFootTargets;
    for (int leg = 0; leg < 4; ++leg) {
        h.value[2 * leg] = static_cast<int16_t>(std::lround(r.path.x_offset_mm * 100));
        h.value[2 * leg + 1] = static_cast<int16_t>(std::lround(-r.path.stance_height_mm * 100));
    }
    return h;
}

proto::GaitWire to_wire(const config::NamedGait& g) {
    proto::GaitWire w{};
    w.period_ms = static_cast<uint16_t>(std::lround(g.genes[0]));
    for (int i = 0; i < 5; ++i) {
        w.phase[i] = static_cast<uint16_t>(std::min(9999L, std::lround(g.genes[1 + 2 * i] * 10000)));
        w.duty[i] = static_cast<uint16_t>(std::lround(g.genes[2 + 2 * i] * 10000));
    }
    w.stride_cmm = static_cast<uint16_t>(std::lround(g.genes[11] * 100));
    return w;
}

struct Window {  // TELEMETRY over one reporting window
    double sum_ma = 0, sum_mv = 0, min_mv = 1e9;
    long n = 0;
};

}  // namespace

int main(int argc, char** argv) {
    double mah = 2300, max_min = 120;
    unsigned seed = 1;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--mah")) mah = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--max-min")) max_min = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--seed")) seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
        else {
            std::fprintf(stderr, "usage: battery_bench [--mah M] [--max-min MIN] [--seed N]\n");
            return 2;
        }
    }
    try {
        simworld::SimWorldOptions o;
        o.camera.enabled = false;  // the camera draws nothing from the pack
        o.recenter_every_trial = true;
        o.seed = seed;
        o.faults.battery.capacity_mah = mah;
        simworld::SimWorld world(o);
        world.start();
        link::ClientOptions co;
        co.port = world.port_path();
        co.keepalive_period = 10ms;
        link::Client client(co);
        client.connect();
        client.set_keepalive(true);
        std::mutex m;
        Window win;
        client.on_telemetry([&](const proto::TelemetryWire& t) {
            std::lock_guard l(m);
            win.sum_ma += t.current_dma * 0.1;
            win.sum_mv += t.bus_mv;
            win.min_mv = std::min<double>(win.min_mv, t.bus_mv);
            ++win.n;
        });
        const char* names[] = {"walk", "rack", "amble", "canter", "trot", "gallop"};
        std::printf("battery_bench: 4 x AA NiMH, %.0f mAh, the main job's first-generation gaits\n", mah);
        std::printf("%8s %8s %10s %10s %10s %6s\n", "t_min", "soc", "mean_mA", "mean_mV", "min_mV", "trials");
        const auto wall0 = std::chrono::steady_clock::now();
        double next_report_s = 300;
        int trials = 0;
        bool low = false;
        proto::EventWire ev{};
        for (int k = 0; !low && world.time_s() < max_min * 60 && world.running(); ++k) {
            const config::NamedGait* g = config::find_named_gait(names[(k / 3) % 6]);
            client.hold_pose(standing(o.robot));
            world.wait_until(world.time_s() + 0.5);
            client.set_gait(to_wire(*g));
            client.start_trial(7, k % 2 ? -1 : 1);
            if (!client.wait_trial_done(60s)) {
                std::fprintf(stderr, "no TRIAL_DONE at t = %.1f s\n", world.time_s());
                return 1;
            }
            ++trials;
            for (const auto& e : client.take_events())
                if (e.code == static_cast<uint8_t>(proto::EventCode::low_battery)) low = true, ev = e;
            if (world.time_s() >= next_report_s || low) {
                std::lock_guard l(m);
                const simworld::SimStats s = world.stats();
                std::printf("%8.1f %8.3f %10.0f %10.0f %10.0f %6d\n", world.time_s() / 60, s.battery_soc,
                            win.sum_ma / std::max(1L, win.n), win.sum_mv / std::max(1L, win.n), win.min_mv, trials);
                std::fflush(stdout);
                win = {};
                next_report_s += 300;
            }
        }
        const simworld::SimStats s = world.stats();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (low)
            std::printf(
                "low-battery EVENT at %.1f min of board time (%d trials): bus %u mV, %.0f mAh used, soc %.3f, "
                "pack %.2f V\n",
                world.time_s() / 60, trials, static_cast<unsigned>(ev.value), s.battery_used_mah, s.battery_soc,
                s.battery_v);
        else
            std::printf("no low-battery EVENT within %.0f min (%d trials): %.0f mAh used, soc %.3f\n", max_min, trials,
                        s.battery_used_mah, s.battery_soc);
        std::printf("wall %.0f s (x%.1f)\n", wall, world.time_s() / wall);
        client.set_keepalive(false);
        world.stop();
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "battery_bench: %s\n", e.what());
        return 1;
    }
}
