// The whole firmware as one object. A target constructs it with its Board and calls
//   begin() once at boot,
//   poll()  as often as it can from the main loop (link input, commands, replies, and the
//           telemetry frames the tick found due),
//   tick(frame_start) every kTickPeriodUs from a timer flag: current sampling, failsafe, trial
//           timing and the telemetry schedule on every tick; the motion (gait scheduler, IK,
//           servo map, slew limiter, servo output) only on the tick that starts a servo frame
//           (frame_start).
// Nothing in here knows which board it runs on (ArduPilot's AP_HAL shape): the ATmega328P
// target, the host emulator and the unit tests run this very code.
//
// States (proto::DeviceState; docs/protocol.md section 3.4 has every command in every state):
//   idle           servos limp: at boot, after STOP from a held pose, after LIMP, after CLEAR_FAULT;
//   holding_pose   HOLD_POSE's pose, or the safe standing pose a trial ends into, whatever ended
//                  it (every foot at (x_offset, -stance_height), the back flat: a robot is not
//                  dropped limp mid-stride);
//   running_trial  START_TRIAL until the trial ends;
//   fault          over-current (in any state): servos off until CLEAR_FAULT, which leaves idle.
// STOP ends a trial into the standing pose and releases a held pose (servos off, idle), so two
// STOPs always leave the robot idle and limp; in idle and fault it changes nothing. LIMP releases
// the servos at once from any state: a trial ends (TRIAL_DONE released), then idle; a fault stays.
// SET_STEERING sets each side's stride scale (core/motion.h); a trial starts with the value in
// force, and while it runs each leg takes a new one when its foot passes x_offset; every end of a trial restores 100/100, so the next
// trial walks the gait as it is unless the host steers it again.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "core/energy.h"
#include "core/firmware_config.h"
#include "core/hal.h"
#include "core/ina219.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl {

constexpr uint32_t kTickHz = 100;
constexpr uint32_t kTickPeriodUs = 1000000UL / kTickHz;
// A servo takes one pulse width per 20 ms frame, so a pose computed between two frame starts
// would never reach it: the motion runs once per frame, on the tick the target marks as the
// frame's start (on the ATmega328P the tick raised at the frame start, 3 ms before the pulses
// rise; the emulator and the tests mark every second tick).
constexpr uint8_t kTicksPerServoFrame = static_cast<uint8_t>(kServoFramePeriodUs / kTickPeriodUs);
static_assert(kServoFramePeriodUs % kTickPeriodUs == 0, "a servo frame is a whole number of ticks");

constexpr uint16_t kFirmwareVersion = 0x0100;  // major << 8 | minor
constexpr uint16_t kDefaultFailsafeMs = 500;
constexpr uint16_t kDefaultTelemetryMs = 50;
// Protection thresholds on the servo supply (MG90S: 4.8-6 V, stall ~700 mA each).
constexpr float kOverCurrentMa = 3000.0f;  // sustained for kOverCurrentTicks => fault (INA219 range: 3.2 A)
constexpr uint8_t kOverCurrentTicks = 20;  // 200 ms: a stall, not the inrush of a pose change
constexpr float kLowBatteryMv = 4300.0f;   // sustained for kLowBatteryTicks => trial ends
constexpr uint8_t kLowBatteryTicks = 20;
constexpr uint8_t kSensorRetryTicks = 100;  // re-probe a missing INA219 once a second
constexpr uint8_t kRxLostTicks = 10;        // EVENT rx_overrun at most every 100 ms

class Firmware {
public:
    // Every member zero: constexpr, so that the MCU's static firmware object is .bss, not start-up
    // code; begin() sets what starts non-zero.
    explicit constexpr Firmware(const hal::Board& board) : board_(board), ina_(board.i2c) {}

    void begin();
    void poll();
    void tick(bool frame_start);

    // Read-only views for targets, the emulator and tests.
    proto::DeviceState state() const { return state_; }
    const FirmwareConfig& config() const { return cfg_; }
    uint16_t servo_pulse_us(uint8_t channel) const;  // 0 when the output is off
    // The joint angle the motion last commanded on a channel (Q16 rad), before the servo map
    // and the slew limiter.
    int32_t target_angle_q16(uint8_t channel) const { return target_q16_[channel]; }
    bool current_sensor_ok() const { return sensor_ok_; }
    const proto::FrameDecoder::Stats& link_stats() const { return decoder_.stats(); }

private:
    // Link
    // f is the decoder's frame: the command, then its reply, built in place.
    void handle_frame(proto::Frame& f);
    void execute(proto::Frame& f);  // decodes the command in f, then writes the reply into f
    void send(const proto::Frame& f);
    void send_message(proto::Outgoing m);  // an unsolicited message (proto::outgoing), next tx seq
    void send_event(proto::EventCode code, uint8_t detail, uint16_t value);
    void send_hello();
    proto::HelloBody hello_body() const;
    // The reply to the command being executed, written over it in the decoder's frame: its type
    // (the acked type) and seq are read from there first.
    void ack();
    void reply(proto::Outgoing body);  // an ACK with a body (proto::outgoing_ack)
    void nack(proto::NackCode code, uint8_t param = proto::kParamNone);

    // Commands (execute has decoded the body and checked the state: see firmware_commands.cpp)
    void cmd_set_gait(const proto::GaitWire& w);
    void cmd_set_servo_cal(const proto::ServoCalWire& w);
    void cmd_set_geometry(const proto::GeometryWire& w);
    void cmd_set_link_config(const proto::LinkConfigWire& w);
    void cmd_hold_pose(const proto::HoldPoseWire& w);
    void cmd_start_trial(const proto::StartTrialWire& w);

    // Motion
    // Every foot at the standing point, the back flat, into the targets; false (targets
    // untouched) if the geometry has no reachable standing pose.
    bool standing_targets();
    void set_target_q16(uint8_t ch, int32_t angle_q16);
    void refresh_servo_maps();  // after any change of cfg_.servo or the slew limit
    void power_servos();        // from limp: the slew limiters start at the targets
    // The four legs and the back at cycle phase cyc into the targets; the first IK failure
    // (the failing leg keeps its previous targets).
    IkStatus trial_pose(uint16_t cyc_q16);
    void enter_safe_pose();
    void go_limp(proto::DeviceState s);  // every pulse off, then state s
    void end_trial(proto::EndReason reason);
    void enter_fault(proto::EventCode why);
    void update_servos();

    // Sensing
    void probe_sensor();  // (re)programs the INA219 and starts its first sample
    void sample_current();
    void check_supply();
    void send_telemetry();
    // The last sample's current in 0.1 mA (ina_.current_dma of it; begin() has programmed the
    // default calibration, so its factor is a constant here).
    int16_t current_dma() const;

    hal::Board board_;
    Ina219 ina_;
    uint8_t tx_seq_ = 0;

    // The last executed command, so that its retransmission (the identical frame: same type,
    // seq, payload length and CRC, the CRC standing for the payload) is not executed again. A
    // state-changing command's reply is kept and sent again as it was: an ACK without a body
    // (the acked type alone) or a NACK, 3 bytes at most. A read-only command (HELLO_REQUEST,
    // PING, GET_*) changes nothing when it runs, so its retransmission is answered afresh from
    // the current state, and its longer reply needs no room in the 2 KB MCU's RAM.
    static constexpr uint8_t kKeptReplyBody = proto::kNackWireSize;
    struct LastCommand {
        uint8_t len;   // the command's payload length
        uint16_t crc;  // the command's CRC
        // The kept reply as a Frame's first bytes: type (ACK or NACK; 0 = none kept: at boot and
        // after a read-only command), seq, len and the payload, kept and restored with one copy
        // each. It names the command too: its seq is the command's and its first payload byte
        // the acked type.
        uint8_t reply[offsetof(proto::Frame, payload) + kKeptReplyBody];
    };
    static bool read_only(uint8_t t);  // t: a command type

    bool cal_defaults_ = false;  // set by begin()
    uint16_t boot_counter_ = 0;
    hal::ResetCause reset_cause_ = hal::ResetCause::unknown;

    bool gait_valid_ = false;
    proto::DeviceState state_ = proto::DeviceState::idle;
    proto::EventCode fault_event_ = static_cast<proto::EventCode>(0);

    // Trial
    uint32_t trial_start_us_ = 0;
    uint32_t cycle_start_us_ = 0;  // start of the gait cycle now running (trial start + done periods)
    uint16_t trial_cycles_ = 0;
    int8_t trial_dir_ = 0;  // set by START_TRIAL before any pose
    // Stride scale per side (left, right; Q8, core/foot_path.h): SET_STEERING's, without the
    // direction (begin() and every end of a trial: 256); and per leg the trial's, direction
    // included, which takes its side's when the foot passes x_offset (core/motion.h).
    int16_t steer_set_q8_[2]{};
    LegSteerQ steer_[kLegCount]{};
    uint16_t cycles_done_ = 0;
    bool have_result_ = false;

    // Servos
    bool servos_on_ = false;

    // Sensor and supply
    Ina219::RawSample sample_{};
    bool sensor_ok_ = false;
    uint8_t sensor_retry_ = 0;
    uint8_t over_current_ticks_ = 0;
    uint8_t low_battery_ticks_ = 0;

    // Link timing
    uint32_t last_rx_us_ = 0;
    uint32_t last_telemetry_us_ = 0;
    bool telemetry_due_ = false;  // a tick found the period over; poll() sends it
    uint8_t rx_lost_ticks_ = 0;   // ticks until poll() takes the receive ring's losses again
    uint16_t failsafe_ms_ = 0;    // begin(): kDefaultFailsafeMs
    uint16_t telemetry_ms_ = 0;   // begin(): kDefaultTelemetryMs

    // Uptime that does not wrap with micros() (which does every ~71 minutes).
    void update_uptime();
    uint32_t uptime_ms_ = 0;
    uint32_t uptime_last_us_ = 0;  // the microsecond the uptime counts up to
    uint8_t uptime_ticks_ = 0;     // ticks since the tick last brought the uptime up to date

    // The large members last: the scalars above stay within the AVR's short displacement
    // (Y/Z + 0..63) from `this`, which keeps every access to them one instruction.
    proto::FrameDecoder decoder_;  // the command being executed is decoder_.frame()
    LastCommand last_command_{};
    FirmwareConfig cfg_{};
    proto::GaitWire gait_{};  // valid while gait_valid_
    MotionPlanQ plan_{};      // gait_ and cfg_ prepared for the tick (at trial start)
    EnergyCounter energy_;
    proto::TrialDoneWire result_{};
    // Without limits of their own: target_us_ is clamped by the servo map and a new calibration
    // pulls the position in (cmd_set_servo_cal), so they stay inside cfg_.servo's.
    SlewCore slew_[hal::kServoCount]{};
    int32_t target_q16_[hal::kServoCount]{};  // joint angles (Q16 rad); pulses follow the calibration
    uint16_t target_us_[hal::kServoCount]{};  // target_q16_ through the servo map
    ServoMapQ map_[hal::kServoCount]{};       // cfg_.servo prepared for the integer map
    uint32_t slew_q8_[hal::kServoCount]{};    // slew limit per servo frame, 1/256 us
    // The IK's constants for the geometry last solved (cfg_.geometry, or one being validated):
    // this board's own, so firmware objects in one process never share them.
    FiveBarSolverQ ik_{};
};

}  // namespace gl
