#include "simworld/experimenter.h"

#include "core/firmware.h"
#include "emulated_board.h"

namespace gl::simworld {

Experimenter::Experimenter(const SimWorldOptions& options, const vision::ArenaSpec& arena, emu::EmulatedBoard& board,
                           twin::Twin& twin)
    : opt_(options), arena_(arena), board_(board), twin_(twin) {}

void Experimenter::request(double x_mm, double y_mm, double heading_rad, const std::string& reason) {
    std::lock_guard l(m_);
    pending_ = true;
    pose_ = {x_mm, y_mm, heading_rad};
    reason_ = reason;
}

std::vector<SimIntervention> Experimenter::take_carries() {
    std::lock_guard l(m_);
    std::vector<SimIntervention> out;
    out.swap(carries_);
    return out;
}

bool Experimenter::apply_pending(LoopStats& stats) {
    Pose p;
    std::string reason;
    {
        std::lock_guard l(m_);
        if (!pending_) return false;
        pending_ = false;
        p = pose_;
        reason.swap(reason_);
    }
    const twin::LedPose from = twin_.led_pose();
    uint16_t hold[9], now[9];
    for (uint8_t ch = 0; ch < 9; ++ch) {
        now[ch] = board_.servos().commanded_us(ch);
        hold[ch] = now[ch] ? now[ch] : opt_.robot.servo[ch].centre_us;
    }
    twin_.set_servo_pulses(hold);
    twin_.reset_pose(p.x_mm, p.y_mm, p.heading_rad, opt_.settle_s);
    twin_.set_servo_pulses(now);
    ++stats.resets;
    if (!reason.empty()) {
        SimIntervention c{static_cast<double>(board_.now_us()) * 1e-6,
                          reason,
                          from.x_mm,
                          from.y_mm,
                          from.heading_rad,
                          p.x_mm,
                          p.y_mm,
                          p.heading_rad};
        std::lock_guard l(m_);
        carries_.push_back(std::move(c));
    }
    return true;
}

void Experimenter::check(LoopStats& stats) {
    stats.fallen = twin_.fallen();
    if (!opt_.auto_recenter) return;
    const Firmware* fw = board_.firmware();
    const bool in_trial = fw && fw->state() == proto::DeviceState::running_trial;
    if (in_trial) trial_seen_ = true;
    if (!fw || in_trial) return;
    const twin::LedPose p = twin_.led_pose();
    const double m = opt_.recenter_margin_mm;
    const bool near = p.x_mm < m || p.y_mm < m || p.x_mm > arena_.length_mm - m || p.y_mm > arena_.width_mm - m;
    const bool after_trial = trial_seen_ && opt_.recenter_every_trial;
    trial_seen_ = false;
    if (!stats.fallen && !near && !after_trial) return;
    {
        std::lock_guard l(m_);
        if (pending_) return;  // a reset_robot() request is already on its way
        pending_ = true;
        pose_ = {opt_.start_x_mm, opt_.start_y_mm, opt_.start_heading_rad};
        reason_ = stats.fallen ? "experimenter: the robot had fallen"
                  : near       ? "experimenter: the LED was within " + std::to_string(static_cast<int>(m)) +
                               " mm of the arena border"
                         : "experimenter: back to the start pose after the trial";
    }
    ++stats.recenters;
}

}  // namespace gl::simworld
