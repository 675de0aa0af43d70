// gaitlab ik --x MM --y MM [--robot FILE]: the five-bar IK of spec §2, exactly the firmware's.
#include <cstdio>
#include <memory>

#include "command.h"
#include "config/robot_file.h"
#include "core/defaults.h"
#include "core/five_bar_ik.h"

namespace {
struct IkArgs {
    double x = 0, y = 0;
    std::string robot;
};

gl::cli::CommandRegistrar reg("ik", [](CLI::App& app) {
    auto a = std::make_shared<IkArgs>();
    auto* sub = app.add_subcommand("ik", "Motor angles (deg) for a foot target in the leg frame");
    sub->add_option("--x", a->x, "foot x in mm (forward, from the midpoint between the motor axes)")->required();
    sub->add_option("--y", a->y, "foot y in mm (up; the foot is below the axes, so usually negative)")->required();
    sub->add_option("--robot", a->robot, "robot description file (TOML); default: built-in geometry");
    sub->callback([a] {
        gl::RobotConfig cfg = a->robot.empty() ? gl::default_robot_config() : gl::config::load_robot_file(a->robot);
        float th1 = 0, th2 = 0;
        gl::IkStatus st = gl::five_bar_ik(cfg.leg, static_cast<float>(a->x), static_cast<float>(a->y), th1, th2);
        if (st != gl::IkStatus::ok) {
            std::fprintf(stderr, "gaitlab ik: target (%.3f, %.3f) mm rejected: %s\n", a->x, a->y,
                         gl::ik_status_name(st));
            throw gl::cli::Exit{2};
        }
        constexpr double kDeg = 180.0 / 3.14159265358979323846;
        std::printf("%.4f %.4f\n", th1 * kDeg, th2 * kDeg);
    });
});
}  // namespace
