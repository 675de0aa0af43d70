#include "rig/link_trial_robot.h"

#include <cmath>
#include <cstdio>

#include "core/wire_convert.h"

namespace gl::rig {

using trainer::TrialFailure;

LinkTrialRobot::LinkTrialRobot(link::Client& client, const RobotConfig& robot, LinkTrialRobotOptions opts)
    : client_(client), robot_(robot), opts_(opts), tele_(std::make_shared<TelemetryStats>()) {
    if (!opts_.clock) opts_.clock = &steady_;
    if (opts_.keepalive_always) client_.set_keepalive(true);
    auto t = tele_;
    client_.on_telemetry([t](const proto::TelemetryWire& w) {
        double ma = w.current_dma / 10.0;
        ++t->frames;
        t->sum_ma += ma;
        t->peak_ma = std::max(t->peak_ma, ma);
        t->min_bus_mv = std::min<double>(t->min_bus_mv, w.bus_mv);
        t->sum_bus_mv += w.bus_mv;
    });
}

void LinkTrialRobot::ensure_link() {
    try {
        if (!client_.connected()) {
            client_.reconnect();
            upload_robot();
        } else if (client_.resets_seen() != resets_at_upload_) {
            upload_robot();
        }
    } catch (const std::exception& e) {
        throw TrialFailure(std::string("link lost: ") + e.what());
    }
}

void LinkTrialRobot::upload_robot() {
    resets_at_upload_ = client_.resets_seen();
    client_.set_link_config(opts_.failsafe_ms, opts_.telemetry_period_ms);
    client_.command(geometry_to_wire(robot_));
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) client_.command(servo_cal_to_wire(ch, robot_.servo[ch]));
}

void LinkTrialRobot::hold_start_pose(double settle_s) {
    ensure_link();
    proto::HoldPoseWire p{};
    p.mode = proto::kHoldFootTargets;
    for (uint8_t leg = 0; leg < kLegCount; ++leg) {
        proto::hold_foot_x(p, leg) = to_i16(robot_.path.x_offset_mm, 100.0f);
        proto::hold_foot_y(p, leg) = to_i16(-robot_.path.stance_height_mm, 100.0f);
    }
    proto::hold_back(p) = 0;
    try {
        // A fault (e.g. over-current in the previous trial) is cleared once the robot is still.
        if (client_.status().state == static_cast<uint8_t>(proto::DeviceState::fault)) client_.clear_fault();
        client_.hold_pose(p);
    } catch (const link::NackError& e) {
        throw TrialFailure(std::string("start pose refused: ") + e.what());
    } catch (const link::LinkError& e) {
        throw TrialFailure(std::string("link lost: ") + e.what());
    }
    opts_.clock->sleep_s(settle_s);
}

void LinkTrialRobot::set_gait(const trainer::Genes& g) {
    for (size_t i = 0; i < g.v.size(); ++i)
        if (!std::isfinite(g.v[i])) throw std::invalid_argument("gene " + std::to_string(i) + " is not finite");
    ensure_link();
    try {
        client_.set_gait(gait_to_wire(trainer::to_firmware_gait(g)));
    } catch (const link::NackError& e) {
        throw TrialFailure(std::string("gait refused by the firmware: ") + e.what());
    } catch (const link::LinkError& e) {
        throw TrialFailure(std::string("link lost: ") + e.what());
    }
}

void LinkTrialRobot::start_trial(int cycles, int direction) {
    ensure_link();
    client_.clear_trial_done();
    client_.take_events();
    *tele_ = TelemetryStats{};
    resets_at_start_ = client_.resets_seen();
    try {
        client_.set_keepalive(true);
        client_.start_trial(static_cast<uint16_t>(cycles), static_cast<int8_t>(direction > 0 ? 1 : -1));
    } catch (const link::NackError& e) {
        keepalive_off();
        throw TrialFailure(std::string("trial refused: ") + e.what());
    } catch (const link::LinkError& e) {
        keepalive_off();
        throw TrialFailure(std::string("link lost: ") + e.what());
    }
}

void LinkTrialRobot::keepalive_off() {
    if (!opts_.keepalive_always) client_.set_keepalive(false);
}

std::string LinkTrialRobot::telemetry_summary() const {
    char buf[200];
    double mean = tele_->frames ? tele_->sum_ma / tele_->frames : 0;
    double mean_bus = tele_->frames ? tele_->sum_bus_mv / tele_->frames : 0;
    std::snprintf(buf, sizeof buf, "frames=%llu mean_ma=%.0f peak_ma=%.0f min_bus_mv=%.0f mean_bus_mv=%.0f",
                  static_cast<unsigned long long>(tele_->frames), mean, tele_->peak_ma,
                  tele_->frames ? tele_->min_bus_mv : 0.0, mean_bus);
    return buf;
}

trainer::TrialOutcome LinkTrialRobot::wait_trial_done(double timeout_s) {
    auto wall = std::chrono::milliseconds(static_cast<long>(timeout_s * opts_.wall_per_robot_s * 1000) + 200);
    auto done = client_.wait_trial_done(wall);
    keepalive_off();
    trainer::TrialOutcome out;
    out.telemetry = telemetry_summary();
    // The firmware's EVENTs of the trial (low_battery with its voltage, over_current with its
    // current, failsafe, ...) go into the journaled summary: "events=low_battery:4280,...".
    std::string events;
    for (const auto& e : client_.take_events())
        events +=
            std::string(events.empty() ? " events=" : ",") + proto::event_name(e.code) + ":" + std::to_string(e.value);
    out.telemetry += events;
    if (client_.resets_seen() != resets_at_start_) {
        out.failure = "board reset during the trial";
        return out;
    }
    if (!done) {
        if (!client_.connected()) throw TrialFailure("link lost during the trial");
        // The TRIAL_DONE frame may have been lost on the line: ask for the result.
        try {
            done = client_.trial_result();
        } catch (const std::exception& e) {
            throw TrialFailure(std::string("no TRIAL_DONE and no result: ") + e.what());
        }
        if (!done) throw TrialFailure("no TRIAL_DONE within " + std::to_string(timeout_s) + " s");
    }
    out.energy_mj = done->energy_uj / 1000.0;
    out.charge_mas = done->charge_uas / 1000.0;
    out.duration_s = done->duration_ms / 1000.0;
    out.end_reason = proto::end_reason_name(done->end_reason);
    auto reason = static_cast<proto::EndReason>(done->end_reason);
    // Over-current (a stalled or jammed servo, or a gait that drives them too hard) is never
    // scored: the trial is retried, and repeated ones pause the session (trainer/fault_policy.h).
    // Everything else but a completed or host-stopped trial is a failed measurement.
    if (reason == proto::EndReason::over_current)
        out.failure = "over-current: the firmware ended the trial (peak " +
                      std::to_string(static_cast<long>(tele_->peak_ma)) + " mA)";
    else if (reason != proto::EndReason::completed && reason != proto::EndReason::stopped_by_host)
        out.failure = std::string("trial ended by the firmware: ") + out.end_reason;
    else if (done->samples == 0) out.failure = "no current samples (sensor missing?)";
    return out;
}

void LinkTrialRobot::set_steering(double left_pct, double right_pct) {
    check_steering(left_pct, right_pct);
    ensure_link();
    try {
        client_.set_steering(static_cast<int8_t>(std::lround(left_pct)), static_cast<int8_t>(std::lround(right_pct)));
    } catch (const link::NackError& e) {
        throw TrialFailure(std::string("steering refused: ") + e.what());
    } catch (const link::LinkError& e) {
        throw TrialFailure(std::string("steering: ") + e.what());
    }
}

void LinkTrialRobot::release() noexcept {
    try {
        keepalive_off();
        if (client_.connected()) client_.limp();
    } catch (...) {
    }
}

void LinkTrialRobot::stop() noexcept {
    try {
        keepalive_off();
        // STOP ends a running trial into the standing pose; while the robot holds a pose, STOP
        // releases its servos (docs/protocol.md 3.4), and the next start pose would then switch
        // them on at full speed from wherever the robot slumped. So STOP only while a trial runs.
        // (A trial ending between the two commands leaves the STOP to release the standing pose;
        // the next hold_start_pose stands the robot up again.)
        if (client_.connected() && client_.status().state == static_cast<uint8_t>(proto::DeviceState::running_trial))
            client_.stop();
    } catch (...) {
    }
}

}  // namespace gl::rig
