// Lifecycle, link handling and the control tick. The command handlers are in
// firmware_commands.cpp.
#include "core/firmware.h"

#include <string.h>

#include "core/config_store.h"
#include "core/defaults.h"
#include "core/foot_path.h"
#include "core/motion.h"
#include "protocol/compiler.h"
#include "protocol/version.h"

namespace gl {
namespace {
// An EVENT on the wire: COBS-encoded frame and delimiter.
constexpr size_t kEventEncodedSize =
    proto::cobs_max_encoded(proto::kFrameHeaderSize + proto::kEventWireSize + proto::kFrameCrcSize) + 1;
// kOverCurrentMa as a raw current register value of the default calibration, the one
// ina_.begin() programs (check_supply only compares once the sensor answered begin()).
constexpr int32_t kOverCurrentRaw = ina219::raw_current_limit_for(kOverCurrentMa, ina219::kDefaultCalibration.lsb_ma);
// x / 10, truncated toward zero, without a 16-bit division (the over-current event would be the
// image's only one, and bring in its library routine): |x| * 52429 >> 19 is floor(|x| / 10) for
// every |x| < 2^16 (the factor is 2^19 / 10 rounded up, off by less than 0.1 over that range).
int16_t div10(int16_t x) {
    const bool neg = x < 0;
    const uint16_t m = static_cast<uint16_t>(neg ? -static_cast<int32_t>(x) : x);
    const uint16_t q = static_cast<uint16_t>((static_cast<uint32_t>(m) * 52429UL) >> 19);
    return static_cast<int16_t>(neg ? -static_cast<int32_t>(q) : q);
}
}  // namespace

void Firmware::begin() {
    steer_set_q8_[0] = steer_set_q8_[1] = kScaleForwardQ8;
    failsafe_ms_ = kDefaultFailsafeMs;
    telemetry_ms_ = kDefaultTelemetryMs;
    // The stored calibration, or (blank, corrupt or invalid: cfg_ then holds part of it) the defaults.
    LoadResult loaded = load_calibration(board_.storage, cfg_, ik_);
    cal_defaults_ = loaded != LoadResult::ok;
    if (loaded != LoadResult::ok) default_firmware_config(cfg_);
    boot_counter_ = bump_boot_counter(board_.storage);
    const hal::ResetCause cause = board_.system.reset_cause();
    reset_cause_ = cause;

    // Limp until told to hold a pose (power_servos then starts the limiters at the targets).
    refresh_servo_maps();
    go_limp(proto::DeviceState::idle);

    probe_sensor();
    uint32_t now = board_.clock.micros();
    uptime_last_us_ = now;
    last_rx_us_ = now;
    last_telemetry_us_ = now;

    send_hello();
    if (cause == hal::ResetCause::watchdog) send_event(proto::EventCode::watchdog_reset, 0, 0);
    if (loaded != LoadResult::ok) send_event(proto::EventCode::storage_defaults, static_cast<uint8_t>(loaded), 0);
    if (!sensor_ok_) send_event(proto::EventCode::sensor_missing, 0, static_cast<uint16_t>(ina_.last_status()));
}

void Firmware::update_uptime() {
    uint32_t now = board_.clock.micros();
    // Whole milliseconds move from the microsecond clock into the uptime; the remainder stays
    // in the difference (uptime_last_us_ advances by what was counted, not to now).
    const uint32_t ms = (now - uptime_last_us_) / 1000;
    uptime_ms_ += ms;
    uptime_last_us_ += ms * 1000;
}

uint16_t Firmware::servo_pulse_us(uint8_t channel) const {
    if (channel >= hal::kServoCount || !servos_on_) return 0;
    return slew_[channel].current();
}

// ---- Link ------------------------------------------------------------------------------------

void Firmware::poll() {
    // The telemetry the last tick found due, before any command can change what it reports: the
    // encoding and the CRC are link work (~3,700 AVR cycles a frame), kept out of the control
    // tick like every reply.
    if (telemetry_due_) {
        telemetry_due_ = false;
        send_telemetry();
    }
    // The bytes the receive ring lost, every kRxLostTicks ticks while there are any. Taken only
    // when the EVENT fits the transmit queue (send() would drop it, and the count with it).
    if (rx_lost_ticks_ == 0 && board_.uart.write_space() >= kEventEncodedSize) {
        rx_lost_ticks_ = kRxLostTicks;
        const uint16_t lost = board_.uart.take_rx_lost();
        if (lost) send_event(proto::EventCode::rx_overrun, 0, lost);
    }
    // A byte at a time: no buffer and no second loop (the ring is read where it is).
    uint8_t byte;
    while (board_.uart.read(&byte, 1) > 0) {
        proto::FrameDecoder::Result r = decoder_.push(byte);
        if (r == proto::FrameDecoder::Result::frame) {
            handle_frame(decoder_.frame());
            // A command that took a tick period or more (SET_GAIT's path check, SAVE_CALIBRATION's
            // EEPROM writes; handle_frame took its start as last_rx_us_) lets the tick run before
            // the next one: the watchdog, fed by ticks alone, then sees at most one long command
            // between two ticks.
            if (board_.clock.micros() - last_rx_us_ >= kTickPeriodUs) return;
        }
    }
}

bool Firmware::read_only(uint8_t t) {
    return t == proto::kHelloRequest || t == proto::kPing || t == proto::kGetGait || t == proto::kGetServoCal ||
           t == proto::kGetGeometry || t == proto::kGetStatus || t == proto::kGetTrialResult;
}

// The kept reply is an ACK or a NACK of the command: its seq is the command's (ack() and nack()
// take it from the command) and its first payload byte the acked type.
static_assert(offsetof(proto::Frame, type) == 0 && offsetof(proto::Frame, seq) == 1 && offsetof(proto::Frame, len) == 2,
              "LastCommand::reply holds a Frame's type, seq, len and payload in that order");
constexpr uint8_t kKeptSeq = offsetof(proto::Frame, seq);
constexpr uint8_t kKeptAckedType = offsetof(proto::Frame, payload);

// noclone: a copy specialised to the MCU's one firmware object would reach every member by a
// 4-byte absolute address; through `this` most are a 2-byte displacement.
// The reply goes into the command's own frame (the decoder's, untouched until the next byte is
// pushed): no second Frame on the stack, and the seq is the command's already.
GL_NOCLONE void Firmware::handle_frame(proto::Frame& f) {
    // Every good frame is link activity for the failsafe, a retransmission too.
    last_rx_us_ = board_.clock.micros();
    update_uptime();
    LastCommand& c = last_command_;
    const uint16_t crc = decoder_.crc();  // before the reply is built over the frame
    if (c.reply[0] != 0 && f.seq == c.reply[kKeptSeq] && f.type == c.reply[kKeptAckedType] && f.len == c.len &&
        crc == c.crc) {
        // A state-changing command retransmitted: its reply again, byte for byte (the payload
        // bytes beyond the kept len are not sent).
        memcpy(&f, c.reply, sizeof c.reply);
    } else {
        // A new command, or a read-only one again (answered afresh from the current state).
        c.len = f.len;
        c.crc = crc;
        const uint8_t type = f.type;
        execute(f);  // every command gets its ACK or NACK (execute reads the command first)
        if (f.len <= kKeptReplyBody && !read_only(type)) memcpy(c.reply, &f, sizeof c.reply);
        else c.reply[0] = 0;
    }
    send(f);
}

void Firmware::send(const proto::Frame& f) {
    uint8_t buf[proto::kMaxEncodedFrame];
    size_t n = proto::encode_frame(f, buf, sizeof buf);
    // Never block the control loop on a full queue: a dropped reply is recovered by the host's
    // retransmission (answered with the kept reply or afresh), a dropped telemetry frame by the next one.
    if (n == 0 || board_.uart.write_space() < n) return;
    board_.uart.write(buf, n);
}

// The one Frame of every unsolicited message (on this routine's stack only).
void Firmware::send_message(proto::Outgoing m) {
    proto::Frame f;
    if (proto::encode(m, f, tx_seq_++)) send(f);
}

void Firmware::send_event(proto::EventCode code, uint8_t detail, uint16_t value) {
    const proto::EventWire e{static_cast<uint8_t>(code), detail, value};
    send_message(proto::outgoing(e));
}

// Out of line: HELLO at boot and the HELLO_REQUEST ACK would each inline a copy.
__attribute__((noinline)) proto::HelloBody Firmware::hello_body() const {
    proto::HelloBody h;
    h.proto_major = proto::kProtocolMajor;
    h.proto_minor = proto::kProtocolMinor;
    h.fw_version = kFirmwareVersion;
    h.robot_id = cfg_.geometry.robot_id;
    h.boot_counter = boot_counter_;
    h.reset_cause = static_cast<uint8_t>(reset_cause_);
    h.flags = static_cast<uint8_t>((cal_defaults_ ? proto::kHelloFlagCalibrationDefaults : 0) |
                                   (sensor_ok_ ? proto::kHelloFlagCurrentSensorOk : 0));
    h.capabilities = static_cast<uint16_t>(proto::kCapTelemetry | proto::kCapCurrentSensor | proto::kCapStorage |
                                           (board_.system.emulated() ? proto::kCapEmulator : 0));
    h.max_payload = proto::kMaxPayload;
    return h;
}

GL_NOCLONE void Firmware::send_hello() { send_message(proto::outgoing(hello_body())); }

void Firmware::ack() {
    proto::Frame& f = decoder_.frame();
    proto::encode_ack(f.type, nullptr, 0, f, f.seq);
}

// Out of line: the one call of every GET_* (and HELLO_REQUEST, PING) reply.
__attribute__((noinline)) void Firmware::reply(proto::Outgoing body) {
    proto::Frame& f = decoder_.frame();
    proto::encode(body, f, f.seq);
}

// Out of line: ~25 call sites (encode_nack is a few stores now, which the compiler would copy
// into each).
__attribute__((noinline)) void Firmware::nack(proto::NackCode code, uint8_t param) {
    proto::Frame& f = decoder_.frame();
    proto::encode_nack(f.type, code, param, f, f.seq);
}

// ---- Motion ----------------------------------------------------------------------------------

bool Firmware::standing_targets() {
    // All four feet at the same target: one IK.
    const proto::GeometryWire& g = cfg_.geometry;
    int32_t front, rear;
    if (ik_.ik(leg_geometry(g), cmm_to_q8(g.x_offset_cmm), -cmm_to_q8(g.stance_height_cmm), front, rear) !=
        IkStatus::ok)
        return false;
    for (uint8_t i = 0; i < kLegCount; ++i) {
        set_target_q16(static_cast<uint8_t>(2 * i), front);
        set_target_q16(static_cast<uint8_t>(2 * i + 1), rear);
    }
    set_target_q16(kBackServo, 0);
    return true;
}

void Firmware::set_target_q16(uint8_t ch, int32_t angle_q16) {
    target_q16_[ch] = angle_q16;
    target_us_[ch] = angle_q16_to_pulse_us(cfg_.servo[ch], map_[ch], angle_q16);
}

void Firmware::power_servos() {
    if (servos_on_) return;
    // From limp, the shaft position is unknown: start the limiters at the targets themselves.
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) slew_[ch].reset(target_us_[ch]);
    servos_on_ = true;
}

void Firmware::refresh_servo_maps() {
    static_assert(kServoFramePeriodUs == 20000, "slew_step_q8(deg/s, scale) is per 20 ms servo frame");
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        const proto::ServoCalWire& c = cfg_.servo[ch];
        map_[ch] = prepare_servo_map(c);
        slew_q8_[ch] = slew_step_q8(cfg_.geometry.max_slew_deg_s, c.scale_dus_per_rad);
        set_target_q16(ch, target_q16_[ch]);  // a held pose follows the new calibration
    }
}

IkStatus Firmware::trial_pose(uint16_t cyc_q16) {
    IkStatus first = IkStatus::ok;
    const FiveBarGeometryQ leg = leg_geometry(cfg_.geometry);
    for (uint8_t i = 0; i < kLegCount; ++i) {
        int32_t front, rear;
        const PhaseQ ph = leg_phase_q(plan_.gait, i, cyc_q16);
        const int16_t side = steer_set_q8_[steer_side(i)];
        const int16_t k = steer_leg_q(steer_[i], ph, static_cast<int16_t>(trial_dir_ < 0 ? -side : side));
        const IkStatus st = leg_pose_at_q(plan_, ik_, leg, i, ph, k, front, rear);
        if (st != IkStatus::ok) {
            if (first == IkStatus::ok) first = st;
            continue;
        }
        set_target_q16(static_cast<uint8_t>(2 * i), front);
        set_target_q16(static_cast<uint8_t>(2 * i + 1), rear);
    }
    set_target_q16(kBackServo, back_pose_q(plan_, cyc_q16));
    return first;
}

void Firmware::enter_safe_pose() {
    if (standing_targets()) {
        power_servos();
        state_ = proto::DeviceState::holding_pose;
    } else {
        // Geometry without a reachable standing pose: going limp is the only safe choice.
        go_limp(proto::DeviceState::idle);
    }
}

// Out of line: boot, STOP, a fault and a geometry without a standing pose.
__attribute__((noinline)) void Firmware::go_limp(proto::DeviceState s) {
    servos_on_ = false;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) board_.servos.set_pulse_us(ch, 0);
    state_ = s;
}

void Firmware::end_trial(proto::EndReason reason) {
    uint32_t now = board_.clock.micros();
    result_.duration_ms = (now - trial_start_us_) / 1000;
    result_.charge_uas = energy_.charge_uas();
    result_.energy_uj = energy_.energy_uj();
    result_.cycles_done = cycles_done_;
    result_.end_reason = static_cast<uint8_t>(reason);
    result_.samples = energy_.samples();
    have_result_ = true;
    steer_set_q8_[0] = steer_set_q8_[1] = kScaleForwardQ8;  // the next trial walks straight
    send_message(proto::outgoing(result_));
    enter_safe_pose();
}

void Firmware::enter_fault(proto::EventCode why) {
    if (state_ == proto::DeviceState::running_trial) end_trial(proto::EndReason::over_current);
    go_limp(proto::DeviceState::fault);
    fault_event_ = why;
    send_event(why, 0, static_cast<uint16_t>(div10(current_dma())));
}

void Firmware::update_servos() {
    if (!servos_on_) return;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) {
        const proto::ServoCalWire& c = cfg_.servo[ch];
        uint16_t p = slew_[ch].step_q8(target_us_[ch], slew_q8_[ch]);
        // The hard limits once more, right at the output: nothing upstream can get past this.
        if (p < c.min_us) p = c.min_us;
        if (p > c.max_us) p = c.max_us;
        board_.servos.set_pulse_us(ch, p);
    }
}

// ---- Sensing ---------------------------------------------------------------------------------

// Out of line: boot and the once-a-second retry of a missing sensor.
__attribute__((noinline)) void Firmware::probe_sensor() { sensor_ok_ = ina_.begin() && ina_.start_sample(); }

void Firmware::sample_current() {
    if (!sensor_ok_) {
        if (++sensor_retry_ >= kSensorRetryTicks) {
            sensor_retry_ = 0;
            probe_sensor();
        }
        return;
    }
    // The sample started one tick ago (the bus read it in the background; take_sample writes
    // sample_ only once both registers are in, so a failed read keeps the last), then the next.
    if (ina_.take_sample(sample_) != hal::I2cStatus::ok || !ina_.start_sample()) {
        sensor_ok_ = false;
        sensor_retry_ = 0;
        send_event(proto::EventCode::sensor_missing, 0, static_cast<uint16_t>(ina_.last_status()));
    }
}

void Firmware::check_supply() {
    if (!sensor_ok_ || state_ == proto::DeviceState::fault) return;
    over_current_ticks_ = static_cast<uint8_t>(sample_.current > kOverCurrentRaw ? over_current_ticks_ + 1 : 0);
    if (over_current_ticks_ >= kOverCurrentTicks) {
        over_current_ticks_ = 0;
        enter_fault(proto::EventCode::over_current);
        return;
    }
    if (state_ != proto::DeviceState::running_trial) return;
    low_battery_ticks_ =
        static_cast<uint8_t>(sample_.bus_mv() < static_cast<uint16_t>(kLowBatteryMv) ? low_battery_ticks_ + 1 : 0);
    if (low_battery_ticks_ >= kLowBatteryTicks) {
        low_battery_ticks_ = 0;
        send_event(proto::EventCode::low_battery, 0, sample_.bus_mv());
        end_trial(proto::EndReason::low_battery);
    }
}

// begin() always programs the default calibration (ina_.begin() sets its factor before it talks
// to the chip), and nothing reads a current before begin().
// noclone (here and at send_hello): see handle_frame.
__attribute__((noinline)) GL_NOCLONE int16_t Firmware::current_dma() const {
    return ina219::current_dma(sample_.current, ina219::kDefaultCalibration.dma_q16);
}

void Firmware::send_telemetry() {
    update_uptime();
    // The record alone on this stack (the frame is send_message's): its fields within the AVR's
    // 63-byte displacement of the frame pointer.
    proto::TelemetryWire t;
    t.t_ms = uptime_ms_;
    t.state = static_cast<uint8_t>(state_);
    t.current_dma = current_dma();
    t.bus_mv = sample_.bus_mv();
    t.charge_uas = energy_.charge_uas();
    t.energy_uj = energy_.energy_uj();
    t.cycles_done = cycles_done_;
    for (uint8_t ch = 0; ch < hal::kServoCount; ++ch) t.servo_us[ch] = servo_pulse_us(ch);
    send_message(proto::outgoing(t));
}

// ---- The control tick --------------------------------------------------------------------------

void Firmware::tick(bool frame_start) {
    // The tick's time first, before any bookkeeping: the pose is the gait at this instant, a
    // fixed few cycles after the tick starts (the once-a-second uptime update below would make
    // every 100th tick's time 40..200 us late on the AVR, and the HIL prediction of the pulse
    // trains times the ticks by their start).
    const uint32_t now = board_.clock.micros();
    // The uptime is brought up to date where it is read (frames, telemetry) and once a second
    // here, so micros() wrapping (every ~71 minutes) is never missed.
    if (++uptime_ticks_ >= kTickHz) {
        uptime_ticks_ = 0;
        update_uptime();
    }
    sample_current();

    if (state_ == proto::DeviceState::running_trial) {
        if (!sensor_ok_) {
            end_trial(proto::EndReason::sensor_missing);
        } else if (failsafe_ms_ && now - last_rx_us_ > static_cast<uint32_t>(failsafe_ms_) * 1000UL) {
            const uint32_t silent_ms = (now - last_rx_us_) / 1000u;
            send_event(proto::EventCode::failsafe, 0, silent_ms > 0xFFFFu ? 0xFFFFu : static_cast<uint16_t>(silent_ms));
            end_trial(proto::EndReason::failsafe);
        } else {
            energy_.add(sample_);
            // cycle_q16 of the time since the trial start, without its 32-bit division (~600
            // cycles a tick): the time since the current cycle began, which a tick (far shorter
            // than a period) carries over a cycle boundary at most once.
            const uint32_t period = plan_.gait.period_us;
            uint32_t in_cycle = now - cycle_start_us_;
            uint16_t done = cycles_done_;
            while (in_cycle >= period) {
                in_cycle -= period;
                cycle_start_us_ += period;
                ++done;
            }
            if (done >= trial_cycles_) {
                cycles_done_ = trial_cycles_;
                end_trial(proto::EndReason::completed);
            } else {
                cycles_done_ = done;
                // All four legs at once, at the frame's own tick: every pulse of a frame comes
                // from one instant of the gait, whichever tick the trial started on.
                if (frame_start) {
                    const IkStatus st = trial_pose(fraction_q16(in_cycle, period));
                    if (st != IkStatus::ok) {
                        send_event(proto::EventCode::unreachable_target, proto::kParamPath, static_cast<uint16_t>(st));
                        end_trial(proto::EndReason::unreachable);
                    }
                }
            }
        }
    }
    check_supply();
    if (frame_start) update_servos();
    // Telemetry frames on the schedule t0 + n * period (last_telemetry_us_ is the last frame's
    // slot, not the tick that found it due): a tick's lateness, or a period that is not a whole
    // number of ticks, moves one frame, never the ones after it. A schedule a whole period
    // behind even after this frame (ticks missed in a long command, telemetry switched back on)
    // starts again from now instead of catching up with a burst.
    if (telemetry_ms_) {
        const uint32_t period = static_cast<uint32_t>(telemetry_ms_) * 1000UL;
        const uint32_t late = now - last_telemetry_us_;
        if (late >= period) {
            last_telemetry_us_ = late - period >= period ? now : last_telemetry_us_ + period;
            telemetry_due_ = true;  // sent by the next poll()
        }
    }
    if (rx_lost_ticks_) --rx_lost_ticks_;  // at 0, poll() takes the receive ring's losses
    // The one watchdog kick: only a completed tick feeds it, so a tick that stopped (its timer
    // dead, the main loop stuck) resets the board however often poll() still runs.
    board_.system.watchdog_kick();
}

}  // namespace gl
