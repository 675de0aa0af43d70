#include "rig/arena_keeping.h"
#include "config/named_gaits.h"

namespace gl::rig {

std::unique_ptr<trainer::ArenaKeeper> make_arena_keeper(Rig& rig, const config::SessionConfig& session,
                                                        trainer::Journal& journal, trainer::ProgressReporter* progress,
                                                        bool keep_in_arena) {
    trainer::ArenaKeeperOptions o;
    o.keep_in_arena = keep_in_arena;
    o.guard.enabled = session.trial.boundary_margin_mm > 0;
    o.guard.arena = rig.arena();
    o.guard.margin_mm = session.trial.boundary_margin_mm;
    o.cycles = session.trial.cycles;
    const config::HomingSettings& h = rig.homing();
    o.homing_gait = trainer::named_gait(h.gait);
    o.budget.max_time_s = h.max_time_s;
    o.budget.max_energy_mj = h.max_energy_mj;
    // The firmware's SET_STEERING (protocol 1.2): the homing walk turns in place and curves.
    o.homing.can_steer = true;
    trainer::TrialRobot& robot = rig.robot();
    auto steer = [&robot](double left_pct, double right_pct) { robot.set_steering(left_pct, right_pct); };
    return std::make_unique<trainer::ArenaKeeper>(o, robot, rig.poses(), journal, rig.assistance(), steer, progress);
}

}  // namespace gl::rig
