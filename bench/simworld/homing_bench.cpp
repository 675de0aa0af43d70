// homing_bench [--cases N] [--seed S] [--trace]
// The homing walk (host/trainer/homing.h) in the whole sim world (the real firmware on the
// emulated board, the twin, the virtual camera and the tracker), in lock-step virtual time: the
// robot walks from target to target, each a start spot as the trial planner makes them (a
// random centre inside the boundary guard's rectangle, a random heading to face, the planner's
// zone and heading tolerances), after a probe walk for its heading as the arena keeper does.
// Prints per target the legs, robot time, energy and walked distance, and a summary; --trace
// prints every leg. The figures that homing changes are judged by (docs/simworld.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "config/named_gaits.h"
#include "link/client.h"
#include "rig/link_trial_robot.h"
#include "rig/sim_clock.h"
#include "simworld/sim_world.h"
#include "trainer/homing.h"
#include "trainer/trial_planner.h"

using namespace gl;

namespace {

double deg(double rad) { return rad * 180 / M_PI; }

const char* kind_name(trainer::HomingStep::Kind k) {
    switch (k) {
    case trainer::HomingStep::Kind::walk: return "walk";
    case trainer::HomingStep::Kind::turn: return "turn";
    case trainer::HomingStep::Kind::arrived: return "arrived";
    }
    return "?";
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    int cases = 20;
    unsigned seed = 1;
    bool trace = false;
    for (int i = 1; i < argc; ++i) {
        const bool more = i + 1 < argc;
        if (!std::strcmp(argv[i], "--cases") && more) {
            cases = std::atoi(argv[++i]);
        } else if (!std::strcmp(argv[i], "--seed") && more) {
            seed = static_cast<unsigned>(std::atoi(argv[++i]));
        } else if (!std::strcmp(argv[i], "--trace")) {
            trace = true;
        } else {
            std::fprintf(stderr, "usage: homing_bench [--cases N] [--seed S] [--trace]\n");
            return 2;
        }
    }
    if (cases < 1 || cases > 1000) {
        std::fprintf(stderr, "--cases: 1..1000\n");
        return 2;
    }
    simworld::SimWorldOptions o;
    o.camera.enabled = true;
    o.lockstep = true;
    o.seed = seed;
    simworld::SimWorld w(o);
    w.start();
    link::ClientOptions co;
    co.port = w.port_path();
    co.driver = w.link_driver();
    co.keepalive_period = std::chrono::milliseconds(10);
    link::Client client(co);
    client.connect();
    rig::SimClock clock(w);
    rig::LinkTrialRobotOptions ro;
    ro.clock = &clock;
    ro.keepalive_always = true;
    rig::LinkTrialRobot robot(client, o.robot, ro);
    robot.upload_robot();
    trainer::HomingParams p;
    p.can_steer = true;
    const config::NamedGait* trot = config::find_named_gait("trot");
    trainer::Genes gait;
    for (size_t k = 0; k < gait.v.size(); ++k) gait.v[k] = trot->genes[k];
    trainer::HomingWalk walk(robot, w.poses(), gait, p, trainer::HomingBudget{},
                             [&robot](double l, double r) { robot.set_steering(l, r); });
    if (trace)
        walk.set_leg_observer(
            [](const trainer::HomingStep& s, const trainer::RobotPose& a, const trainer::RobotPose& b) {
                std::printf("    %-4s dir %+d cycles %d steer %4.0f/%4.0f  (%5.0f,%5.0f) -> (%5.0f,%5.0f)",
                            kind_name(s.kind), s.direction, s.cycles, s.left_pct, s.right_pct, a.x_mm, a.y_mm, b.x_mm,
                            b.y_mm);
                if (b.heading_known) std::printf(" heading %6.1f", deg(b.heading_rad));
                std::printf("\n");
            });

    const trainer::PlannerConfig pc;
    trainer::BoundaryGuard guard;
    const double lo_x = guard.margin_mm + pc.zone_tol_x_mm, hi_x = guard.arena.length_mm - lo_x;
    const double lo_y = guard.margin_mm + pc.zone_tol_y_mm, hi_y = guard.arena.width_mm - lo_y;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(lo_x, hi_x), uy(lo_y, hi_y), uh(-M_PI, M_PI);

    std::printf("%4s %16s %8s %5s %8s %9s %8s  %s\n", "case", "target", "heading", "legs", "time_s", "energy_mJ",
                "dist_mm", "result");
    std::vector<double> legs, times, energies, dists;
    int ok = 0;
    double probe_time = 0;
    for (int c = 0; c < cases; ++c) {
        trainer::HomingTarget t;
        t.x_mm = ux(rng);
        t.y_mm = uy(rng);
        t.heading_rad = uh(rng);
        t.tol_x_mm = pc.zone_tol_x_mm;
        t.tol_y_mm = pc.zone_tol_y_mm;
        t.heading_tol_rad = pc.heading_tol_rad;
        t.any_end = false;
        trainer::RobotPose pose;
        trainer::HomingResult probe;
        try {
            pose = walk.locate();
            // The way with more room, as the arena keeper probes.
            const double fwd = trainer::room_mm(guard, pose.x_mm, pose.y_mm, w.led_truth().heading_rad);
            const double back = trainer::room_mm(guard, pose.x_mm, pose.y_mm, w.led_truth().heading_rad + M_PI);
            walk.probe(pose, probe, fwd >= back ? 2 : -2);
        } catch (const trainer::TrialFailure& e) {
            std::printf("%4d probe failed: %s\n", c, e.what());
            continue;
        }
        probe_time += probe.time_s;
        const trainer::HomingResult r = walk.run(pose, t);
        const twin::LedPose truth = w.led_truth();
        const double herr = std::remainder(truth.heading_rad - t.heading_rad, 2 * M_PI);
        std::printf("%4d (%6.0f,%6.0f) %8.1f %5d %8.2f %9.0f %8.0f  %s (heading error %.1f deg)\n", c, t.x_mm, t.y_mm,
                    deg(t.heading_rad), r.legs, r.time_s, r.energy_mj, r.distance_mm,
                    r.success ? "reached" : r.reason.c_str(), deg(herr));
        std::fflush(stdout);
        ok += r.success ? 1 : 0;
        legs.push_back(r.legs);
        times.push_back(r.time_s);
        energies.push_back(r.energy_mj);
        dists.push_back(r.distance_mm);
    }
    double sum_t = 0, sum_l = 0, sum_e = 0;
    for (size_t i = 0; i < times.size(); ++i) {
        sum_t += times[i];
        sum_l += legs[i];
        sum_e += energies[i];
    }
    const double n = std::max<size_t>(1, times.size());
    std::printf(
        "\nreached %d of %d; per walk: legs mean %.1f median %.0f, time mean %.2f s median %.2f s, energy "
        "mean %.0f mJ, distance median %.0f mm; probes %.1f s in all; virtual time %.0f s\n",
        ok, cases, sum_l / n, median(legs), sum_t / n, median(times), sum_e / n, median(dists), probe_time,
        w.stats().sim_time_s);
    client.set_keepalive(false);
    return ok == cases ? 0 : 1;
}
