// The command handler: one function per command, each validating every parameter before it
// changes anything, and naming the offending one in its NACK (and an EVENT for gait genes).
#include <string.h>

#include "core/config_store.h"
#include "core/firmware.h"
#include "core/five_bar_ik.h"
#include "core/foot_path.h"
#include "core/gait_validation.h"
#include "core/motion.h"
#include "protocol/compiler.h"

namespace gl {

using proto::NackCode;
using State = proto::DeviceState;

namespace {
// The state checks every command shares, after the length and before its own: refused while a
// fault is active (fault_active, checked first) or while a trial runs (wrong_state).
bool refused_in_fault(uint8_t t) { return t == proto::kHoldPose || t == proto::kStartTrial; }
bool refused_in_trial(uint8_t t) {
    return t == proto::kSetGait || t == proto::kSetServoCal || t == proto::kSetGeometry ||
           t == proto::kSaveCalibration || refused_in_fault(t);
}
}  // namespace

void Firmware::execute(proto::Frame& f) {
    const uint8_t t = f.type;
    proto::CommandBody b;
    // The command's place in the catalogue, a dense value for the switch: its 18 cases are one
    // jump table of 18 entries (the command types themselves span 39 values, 0x01..0x27).
    const uint8_t i = proto::decode_command_index(f, b);
    if (i == proto::kNotCommand) return nack(NackCode::unknown_type);
    if (i == proto::kBadLength) return nack(NackCode::bad_length);
    if (state_ == State::fault && refused_in_fault(t)) return nack(NackCode::fault_active);
    if (state_ == State::running_trial && refused_in_trial(t)) return nack(NackCode::wrong_state);
    switch (i) {
    case proto::command_index(proto::kHelloRequest): return reply(proto::outgoing_ack(hello_body()));
    case proto::command_index(proto::kPing): {
        proto::PingAckWire a;
        a.uptime_ms = uptime_ms_;
        a.len = b.ping.len;
        memcpy(a.echo, b.ping.echo, b.ping.len);
        return reply(proto::outgoing_ack(a));
    }
    case proto::command_index(proto::kSetGait): return cmd_set_gait(b.gait);
    case proto::command_index(proto::kGetGait):
        if (!gait_valid_) return nack(NackCode::no_result);
        return reply(proto::outgoing_ack(gait_));
    case proto::command_index(proto::kSetServoCal): return cmd_set_servo_cal(b.servo_cal);
    case proto::command_index(proto::kGetServoCal):
        if (b.servo_index.index >= hal::kServoCount) return nack(NackCode::bad_parameter, 0);
        return reply(proto::outgoing_ack(cfg_.servo[b.servo_index.index]));
    case proto::command_index(proto::kSetGeometry): return cmd_set_geometry(b.geometry);
    case proto::command_index(proto::kGetGeometry): return reply(proto::outgoing_ack(cfg_.geometry));
    case proto::command_index(proto::kSaveCalibration):
        if (!save_calibration(board_.storage, cfg_)) return nack(NackCode::storage_failed);
        cal_defaults_ = false;
        return ack();
    case proto::command_index(proto::kSetLinkConfig): return cmd_set_link_config(b.link_config);
    case proto::command_index(proto::kHoldPose): return cmd_hold_pose(b.hold_pose);
    case proto::command_index(proto::kStartTrial): return cmd_start_trial(b.start_trial);
    case proto::command_index(proto::kStop):
        // A trial ends into the standing pose (a robot is not dropped mid-stride), a held pose
        // releases the servos: two STOPs always leave the robot idle and limp. Idle and fault
        // (servos off already) stay as they are.
        if (state_ == State::running_trial) end_trial(proto::EndReason::stopped_by_host);
        else if (state_ == State::holding_pose) go_limp(State::idle);
        return ack();
    case proto::command_index(proto::kGetStatus): {
        proto::StatusWire s;
        s.state = static_cast<uint8_t>(state_);
        s.fault_event = static_cast<uint8_t>(fault_event_);
        s.uptime_ms = uptime_ms_;
        const proto::FrameDecoder::Stats& st = decoder_.stats();
        s.rx_frames_ok = static_cast<uint16_t>(st.frames);
        s.rx_frames_bad = static_cast<uint16_t>(st.crc_errors + st.cobs_errors + st.length_errors + st.overruns);
        return reply(proto::outgoing_ack(s));
    }
    case proto::command_index(proto::kGetTrialResult):
        if (!have_result_) return nack(NackCode::no_result);
        return reply(proto::outgoing_ack(result_));
    case proto::command_index(proto::kClearFault):
        if (state_ == State::fault) {
            state_ = State::idle;  // servos stay limp until the host asks for a pose
            fault_event_ = static_cast<proto::EventCode>(0);
        }
        return ack();
    case proto::command_index(proto::kSetSteering): {
        // In any state: a setting that moves nothing by itself (a running trial's legs take it).
        const int8_t pct[2] = {b.steering.left_pct, b.steering.right_pct};
        for (uint8_t s = 0; s < 2; ++s)
            if (pct[s] < -proto::kSteeringMaxPct || pct[s] > proto::kSteeringMaxPct)
                return nack(NackCode::bad_parameter, s);
        for (uint8_t s = 0; s < 2; ++s) steer_set_q8_[s] = steer_scale_q8(pct[s]);
        return ack();
    }
    case proto::command_index(proto::kLimp):
        // Every pulse off now, whatever the state: a trial ends first (its TRIAL_DONE, then the
        // release); a fault stays a fault (its servos are off already; CLEAR_FAULT leaves it).
        if (state_ == State::running_trial) end_trial(proto::EndReason::released);
        if (state_ != State::fault) go_limp(State::idle);
        return ack();
    }
}

void Firmware::cmd_set_gait(const proto::GaitWire& w) {
    const ParamCheck pc = validate_gait(w, cfg_.geometry, ik_);
    if (!pc.ok) {
        bool path = pc.param_index == kParamPath;
        send_event(path ? proto::EventCode::unreachable_target : proto::EventCode::bad_parameter, pc.param_index,
                   static_cast<uint16_t>(pc.ik));
        return nack(path ? NackCode::unreachable : NackCode::bad_parameter, pc.param_index);
    }
    gait_ = w;
    gait_valid_ = true;
    ack();
}

// Field indices in ServoCalWire order, for NACK param_index.
void Firmware::cmd_set_servo_cal(const proto::ServoCalWire& w) {
    const uint8_t bad = check_servo_calibration(w);
    if (bad != kParamNone) return nack(NackCode::bad_parameter, bad);
    cfg_.servo[w.index] = w;
    slew_[w.index].clamp_to(w.min_us, w.max_us);  // validated: min < max
    refresh_servo_maps();
    ack();
}

// Field indices in GeometryWire order, for NACK param_index.
void Firmware::cmd_set_geometry(const proto::GeometryWire& w) {
    // Checked on the record alone, so cfg_ is untouched on a refusal.
    const ParamCheck pc = check_geometry(w, ik_);
    if (!pc.ok) return nack(pc.ik != IkStatus::ok ? NackCode::unreachable : NackCode::bad_parameter, pc.param_index);
    cfg_.geometry = w;
    refresh_servo_maps();  // the slew limit is part of the geometry record
    if (gait_valid_ && !validate_gait(gait_, cfg_.geometry, ik_).ok) gait_valid_ = false;
    ack();
}

void Firmware::cmd_set_link_config(const proto::LinkConfigWire& w) {
    uint16_t fs = w.failsafe_timeout_ms ? w.failsafe_timeout_ms : kDefaultFailsafeMs;
    if (fs < 50 || fs > 10000) return nack(NackCode::bad_parameter, 0);
    if (w.telemetry_period_ms != 0 && (w.telemetry_period_ms < 10 || w.telemetry_period_ms > 10000))
        return nack(NackCode::bad_parameter, 1);
    failsafe_ms_ = fs;
    telemetry_ms_ = w.telemetry_period_ms;
    ack();
}

// Out of line: its 36-byte angle array would sit in execute()'s frame, beyond the AVR's 63-byte
// displacement for the frame's other variables; noclone: members through this (see handle_frame).
// A pose is accepted only when every servo can take it unclamped: the NACK names the HoldPoseWire
// field (0 mode, 1 + k value[k]; a foot target by its x, 1 + 2i) and nothing changes.
__attribute__((noinline)) GL_NOCLONE void Firmware::cmd_hold_pose(const proto::HoldPoseWire& w) {
    const bool feet = w.mode == proto::kHoldFootTargets;
    if (!feet && w.mode != proto::kHoldServoAngles) return nack(NackCode::bad_parameter, 0);
    // Every value as a joint angle (the servo angles mode, and the back in both); in the foot
    // targets mode each leg's IK overwrites its two.
    int32_t angles_q16[hal::kServoCount];
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) angles_q16[ch] = cdeg_to_q16(w.value[ch]);
    const FiveBarGeometryQ leg = leg_geometry(cfg_.geometry);
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        uint8_t field = static_cast<uint8_t>(ch + 1);  // value[ch]
        if (feet && ch < kBackServo) {
            field = ch | 1;  // leg ch / 2's x: value[ch & ~1]
            // The leg's IK at its front motor's channel: the solver writes the angles only for an
            // accepted target.
            if ((ch & 1) == 0 && ik_.ik(leg, cmm_to_q8(w.value[ch]), cmm_to_q8(w.value[ch + 1]), angles_q16[ch],
                                        angles_q16[ch + 1]) != IkStatus::ok)
                return nack(NackCode::unreachable, field);
        }
        // The servo map's own pulse, before its clamp: at a limit is accepted, beyond it is not.
        const proto::ServoCalWire& c = cfg_.servo[ch];
        const uint16_t p = angle_q16_to_unclamped_us(c, map_[ch], angles_q16[ch]);
        if (p < c.min_us || p > c.max_us) return nack(NackCode::bad_parameter, field);
    }
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) set_target_q16(ch, angles_q16[ch]);
    power_servos();
    state_ = State::holding_pose;
    ack();
}

void Firmware::cmd_start_trial(const proto::StartTrialWire& w) {
    if (!gait_valid_) return nack(NackCode::wrong_state);
    if (w.cycles < 1 || w.cycles > 1000) return nack(NackCode::bad_parameter, 0);
    if (w.direction != 1 && w.direction != -1) return nack(NackCode::bad_parameter, 1);
    // The tick's integer plan of the gait; the pose at t = 0 (all four legs) must be reachable.
    if (!prepare_motion_q(gait_, cfg_.geometry, plan_)) return nack(NackCode::wrong_state);
    const int8_t prev_dir = trial_dir_;
    trial_dir_ = w.direction;
    // The trial starts at the steering in force, on every leg from its first pose.
    for (uint8_t i = 0; i < kLegCount; ++i) {
        const int16_t side = steer_set_q8_[steer_side(i)];
        steer_[i].scale_q8 = w.direction < 0 ? static_cast<int16_t>(-side) : side;
    }
    int32_t saved_q16[hal::kServoCount];
    memcpy(saved_q16, target_q16_, sizeof saved_q16);
    if (trial_pose(0) != IkStatus::ok) {
        trial_dir_ = prev_dir;
        for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) set_target_q16(ch, saved_q16[ch]);
        return nack(NackCode::unreachable, kParamPath);
    }
    trial_cycles_ = w.cycles;
    trial_start_us_ = board_.clock.micros();
    cycle_start_us_ = trial_start_us_;
    last_rx_us_ = trial_start_us_;
    cycles_done_ = 0;
    low_battery_ticks_ = 0;
    // energy_.reset(ina_.current_lsb_ma(), kTickPeriodUs * 1e-6f) with the factors folded at
    // compile time: the LSB is the default calibration's once ina_.begin() has run (which also
    // sets the calibration register value), 0 before.
    constexpr float kDtS = kTickPeriodUs * 1e-6f;
    constexpr uint16_t kCharge = EnergyCounter::charge_factor_q8(ina219::kDefaultCalibration.lsb_ma, kDtS);
    constexpr float kEnergyScale = EnergyCounter::energy_scale_q16(ina219::kDefaultCalibration.lsb_ma, kDtS);
    static_assert(kCharge == 250 && kEnergyScale > 65535.5f && kEnergyScale < 65536.5f,
                  "the 3.2 A / 0.1 ohm factors: 250 and one unit per 1/256 uJ (core/energy.h)");
    const bool begun = ina_.calibration() != 0;
    energy_.reset_q8(begun ? kCharge : 0);
    power_servos();
    state_ = State::running_trial;
    ack();
}

}  // namespace gl
