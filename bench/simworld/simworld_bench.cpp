// simworld_bench [--no-thread] [--fps F] [--size WxH] [--dt MS] [--keepalive MS] [--trials N]
// One 7-cycle trial of the paper's active-back gait (per configuration) through the whole sim
// world: gl::link::Client over the pty -> emulated firmware -> twin -> virtual camera ->
// ArenaTracker. Prints sim steps/s, frames/s, render/track ms per frame, the speed-up over real
// time and where the loop's time went; with and without rendering + tracking.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "protocol/paper_gaits.h"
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

struct Config {
    bool camera = true, thread = true;
    int w = 320, h = 240;  // the SimWorldOptions defaults
    double fps = 30, dt_ms = 2, keepalive_ms = 10;
    int trials = 1;
};

void run(const Config& c) {
    simworld::SimWorldOptions o;
    o.camera.enabled = c.camera;
    o.camera.width = c.w, o.camera.height = c.h, o.camera.fps = c.fps;
    o.vision_thread = c.thread;
    o.timestep_s = c.dt_ms * 1e-3;
    simworld::SimWorld world(o);
    double err2 = 0, err_max = 0;
    long err_n = 0;  // tracked vs the twin's truth (written by the vision side, read after stop)
    world.on_frame([&](const simworld::FrameRecord& f) {
        if (!f.sample.valid) return;
        const double e = std::hypot(f.sample.x_mm - f.truth_x_mm, f.sample.y_mm - f.truth_y_mm);
        err2 += e * e, err_max = std::max(err_max, e), ++err_n;
    });
    world.start();
    link::ClientOptions co;
    co.port = world.port_path();
    co.keepalive_period = std::chrono::milliseconds(static_cast<int>(c.keepalive_ms));
    link::Client client(co);
    client.connect();
    client.hold_pose(standing(o.robot));
    world.wait_until(world.time_s() + 0.3, 10);
    client.set_gait(gl::proto::paper_active_gait_wire());
    const auto before = world.stats();
    const double x0 = world.led_truth().x_mm;
    client.set_keepalive(true);
    const auto w0 = std::chrono::steady_clock::now();
    double total_sim = 0;
    int dir = 1;
    proto::TrialDoneWire done{};
    for (int k = 0; k < c.trials; ++k, dir = -dir) {
        const double s0 = world.time_s();
        client.start_trial(7, static_cast<int8_t>(dir));
        auto d = client.wait_trial_done(60s);
        if (!d) {
            std::printf("  no TRIAL_DONE (%s)\n", world.error().c_str());
            return;
        }
        done = *d;
        total_sim += world.time_s() - s0;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    client.set_keepalive(false);
    const auto st = world.stats();
    const double x1 = world.led_truth().x_mm;
    world.stop();
    const double steps = double(st.physics_steps - before.physics_steps);
    const double frames = double(st.frames - before.frames);
    std::printf("camera %s%s %dx%d @ %.0f fps, dt %.1f ms, keepalive %.0f ms, %d trial(s):\n", c.camera ? "on" : "off",
                c.camera ? (c.thread ? " (vision thread)" : " (inline)") : "", c.w, c.h, c.fps, c.dt_ms, c.keepalive_ms,
                c.trials);
    std::printf("  trial sim %.2f s in %.2f s wall: speed-up x%.1f | %.0f steps/s, %.0f frames/s\n", total_sim, wall,
                total_sim / wall, steps / wall, frames / wall);
    std::printf("  render %.2f ms/frame, track %.2f ms/frame (%llu frames, %llu valid)\n", st.render_ms, st.track_ms,
                (unsigned long long)st.frames, (unsigned long long)st.valid_samples);
    if (err_n)
        std::printf("  tracking error vs twin truth: rms %.3f mm, max %.3f mm (%ld frames)\n", std::sqrt(err2 / err_n),
                    err_max, err_n);
    std::printf(
        "  loop time (whole run %.2f s wall): board %.2f s, physics %.2f s, vision inline %.2f s, "
        "vision wait %.2f s, guard wait %.2f s (%llu waits, %llu timeouts)\n",
        st.wall_s, st.board_s, st.physics_s, st.vision_inline_s, st.vision_wait_s, st.guard_wait_s,
        (unsigned long long)st.guard_waits, (unsigned long long)st.guard_timeouts);
    std::printf("  last trial: %u ms, energy %.1f J, charge %.2f A*s, end reason %u; LED dx %.1f mm\n",
                done.duration_ms, done.energy_uj * 1e-6, done.charge_uas * 1e-6, done.end_reason, x1 - x0);
}

}  // namespace

int main(int argc, char** argv) {
    Config base;
    bool only = false;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto val = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
        if (a == "--no-thread") base.thread = false;
        else if (a == "--fps") base.fps = std::stod(val());
        else if (a == "--size") std::sscanf(val().c_str(), "%dx%d", &base.w, &base.h);
        else if (a == "--dt") base.dt_ms = std::stod(val());
        else if (a == "--keepalive") base.keepalive_ms = std::stod(val());
        else if (a == "--trials") base.trials = std::stoi(val());
        else if (a == "--no-camera") base.camera = false, only = true;
        else if (a == "--only") only = true;
        else {
            std::fprintf(stderr,
                         "usage: simworld_bench [--no-thread] [--no-camera] [--only] [--fps F] [--size WxH] "
                         "[--dt MS] [--keepalive MS] [--trials N]\n");
            return 2;
        }
    }
    try {
        run(base);
        if (!only) {
            Config c = base;
            c.camera = false;
            run(c);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "simworld_bench: %s\n", e.what());
        return 1;
    }
}
