// Message catalogue of the gaitlab serial protocol: type values, codes, one struct per payload
// and its encode/decode. Units are fixed point (see each field and docs/protocol.md); the
// firmware holds and validates these records as they are (core/firmware_config.h); the host
// converts its float quantities to and from them (core/wire_convert.h).
//
// encode(x, frame, seq) fills a whole Frame; it returns false only for a PING echo longer than
// kPingMaxEcho (every body fits a frame). decode(frame, x) checks the type and the exact payload
// length and returns false on mismatch, x untouched; it does not check value ranges (that is the
// command handler's job, so it can name the offending parameter in a NACK).
//
// The same codec runs on the MCU and on the host: each payload struct is its own wire image, so
// a body is copied byte for byte, described by one byte (its fixed size and whether an echo
// follows; messages.cpp).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "protocol/frame.h"
#include "protocol/version.h"
#include "protocol/wire.h"

namespace gl {
namespace proto {

// ---- Message types ---------------------------------------------------------------------
// Host -> device commands. Each is answered by exactly one ACK or NACK with the command's seq.
constexpr uint8_t kHelloRequest = 0x01;
constexpr uint8_t kPing = 0x02;
constexpr uint8_t kSetGait = 0x10;
constexpr uint8_t kGetGait = 0x11;
constexpr uint8_t kSetServoCal = 0x12;
constexpr uint8_t kGetServoCal = 0x13;
constexpr uint8_t kSetGeometry = 0x14;
constexpr uint8_t kGetGeometry = 0x15;
constexpr uint8_t kSaveCalibration = 0x16;
constexpr uint8_t kSetLinkConfig = 0x17;
constexpr uint8_t kHoldPose = 0x20;
constexpr uint8_t kStartTrial = 0x21;
constexpr uint8_t kStop = 0x22;
constexpr uint8_t kGetStatus = 0x23;
constexpr uint8_t kGetTrialResult = 0x24;
constexpr uint8_t kClearFault = 0x25;
constexpr uint8_t kSetSteering = 0x26;  // since 1.2
constexpr uint8_t kLimp = 0x27;         // since 1.2
// Device -> host.
constexpr uint8_t kHello = 0x40;
constexpr uint8_t kTelemetry = 0x41;
constexpr uint8_t kTrialDone = 0x42;
constexpr uint8_t kEvent = 0x43;
constexpr uint8_t kAck = 0x70;
constexpr uint8_t kNack = 0x71;

// True for the host -> device command types listed above.
bool is_command(uint8_t type);

// ---- Codes ---------------------------------------------------------------------------------
enum class NackCode : uint8_t {
    unknown_type = 1,
    bad_length = 2,
    bad_parameter = 3,
    wrong_state = 4,
    unreachable = 5,
    storage_failed = 6,
    no_result = 7,
    fault_active = 8,
};

enum class EventCode : uint8_t {
    watchdog_reset = 1,
    over_current = 2,
    low_battery = 3,
    bad_parameter = 4,
    sensor_missing = 5,
    failsafe = 6,
    storage_defaults = 7,
    unreachable_target = 8,
    link_errors = 9,
    boot = 10,
    rx_overrun = 11,  // value: received bytes lost since the last one (the device's ring was full)
};

enum class EndReason : uint8_t {
    completed = 0,
    stopped_by_host = 1,
    failsafe = 2,
    over_current = 3,
    low_battery = 4,
    sensor_missing = 5,
    unreachable = 6,
    fault = 7,
    released = 8,  // LIMP during the trial (since 1.2): the servos are off after it
};

enum class DeviceState : uint8_t { idle = 0, holding_pose = 1, running_trial = 2, fault = 3 };

enum class ResetCause : uint8_t {
    unknown = 0,
    power_on = 1,
    external = 2,
    brown_out = 3,
    watchdog = 4,
    software = 5,
};

// HelloBody::flags bits.
constexpr uint8_t kHelloFlagCalibrationDefaults = 1u << 0;  // storage blank/corrupt: defaults in use
constexpr uint8_t kHelloFlagCurrentSensorOk = 1u << 1;
// HelloBody::capabilities bits.
constexpr uint16_t kCapTelemetry = 1u << 0;
constexpr uint16_t kCapCurrentSensor = 1u << 1;
constexpr uint16_t kCapStorage = 1u << 2;
constexpr uint16_t kCapEmulator = 1u << 3;

// Parameter index carried by NACK param_index and EVENT detail (bad_parameter): the gene order
// of spec §3, then the foot path.
constexpr uint8_t kParamPeriod = 0;                                                   // T
constexpr uint8_t param_phase(uint8_t i) { return static_cast<uint8_t>(1 + 2 * i); }  // phi_{i+1}; i = 4: back
constexpr uint8_t param_duty(uint8_t i) { return static_cast<uint8_t>(2 + 2 * i); }   // psi_{i+1}; i = 4: back
constexpr uint8_t kParamStride = 11;                                                  // L
constexpr uint8_t kParamPath = 12;                                                    // an unreachable foot target
constexpr uint8_t kParamNone = 0xFF;

constexpr uint8_t kPingMaxEcho = 16;
constexpr uint8_t kServoChannels = 9;  // leg i: front motor 2i, rear 2i+1; back = 8
constexpr uint8_t kMaxAckBody = kMaxPayload - 1;

// ---- Payload structs: each is its own wire image --------------------------------------------
// Field order = wire order, packed to one byte (the AVR's alignment anyway, so its layout is the
// same), and the wire is little-endian like every target: a struct's bytes are its payload.
// messages.cpp checks each struct's size against its kXxxSize constant. A field can therefore
// sit at an odd offset. GL_WIRE packs with the type attribute rather than #pragma pack: with it
// the compiler knows that every field may be misaligned, so it reads and writes x.field safely
// and refuses to bind a non-const reference to a field (as doctest's CHECK(x.field == v) does
// through its forwarding reference); a const reference binds to a copy, and taking a field's
// address is warned of (-Waddress-of-packed-member). So no misaligned access can be written by
// accident: use a field through the struct or copy it into a local.
#define GL_WIRE __attribute__((packed))
// SET_GAIT payload and GET_GAIT ACK body. Index order of phase/duty: LH, LF, RH, RF, back.
struct GL_WIRE GaitWire {
    uint16_t period_ms;   // T
    uint16_t phase[5];    // phi, 1/10000 of T, valid 0..9999
    uint16_t duty[5];     // psi, 1/10000 of T, valid 0..10000
    uint16_t stride_cmm;  // L, 0.01 mm
};
constexpr uint8_t kGaitWireSize = 24;

// SET_SERVO_CAL payload and GET_SERVO_CAL ACK body.
struct GL_WIRE ServoCalWire {
    uint8_t index;  // 0..8
    uint16_t centre_us;
    int8_t direction;            // +1 / -1
    uint16_t scale_dus_per_rad;  // 0.1 us per rad
    int16_t zero_cdeg;           // 0.01 deg
    uint16_t min_us;
    uint16_t max_us;
};
constexpr uint8_t kServoCalWireSize = 12;

// GET_SERVO_CAL payload.
struct GL_WIRE ServoIndexWire {
    uint8_t index;
};
constexpr uint8_t kServoIndexWireSize = 1;

// SET_GEOMETRY payload and GET_GEOMETRY ACK body.
struct GL_WIRE GeometryWire {
    uint16_t robot_id;
    uint16_t axis_separation_cmm;
    uint16_t crank_cmm;
    uint16_t distal_cmm;
    uint16_t singularity_margin_cdeg;
    uint16_t stance_height_cmm;
    uint16_t swing_height_cmm;
    int16_t x_offset_cmm;
    uint16_t back_amplitude_cdeg;
    uint16_t max_slew_deg_s;
};
constexpr uint8_t kGeometryWireSize = 20;

struct GL_WIRE LinkConfigWire {
    uint16_t failsafe_timeout_ms;  // 0 = default (500 ms)
    uint16_t telemetry_period_ms;  // 0 = no telemetry
};
constexpr uint8_t kLinkConfigWireSize = 4;

// HOLD_POSE. Both modes carry 9 int16 after the mode byte:
//  mode 0 (kHoldFootTargets): value = x0, y0, x1, y1, x2, y2, x3, y3 (foot targets in 0.01 mm,
//         legs LH, LF, RH, RF, leg frame), back bend in 0.01 deg;
//  mode 1 (kHoldServoAngles): value[c] = joint angle of servo channel c in 0.01 deg (leg frame,
//         from +x counter-clockwise; channel 8 = back bend).
constexpr uint8_t kHoldFootTargets = 0;
constexpr uint8_t kHoldServoAngles = 1;
struct GL_WIRE HoldPoseWire {
    uint8_t mode;
    int16_t value[9];
};
constexpr uint8_t kHoldPoseWireSize = 19;

struct GL_WIRE StartTrialWire {
    uint16_t cycles;   // 1..1000
    int8_t direction;  // +1 forward, -1 backward
};
constexpr uint8_t kStartTrialWireSize = 3;

// SET_STEERING: the stride scale of each side's legs in percent (left = LH, LF; right = RH, RF),
// -100..100. 100/100 is the gait as it is; a negative scale plays that side's stride reversed.
// It multiplies START_TRIAL's direction: the side's stride is direction x scale.
struct GL_WIRE SteeringWire {
    int8_t left_pct;
    int8_t right_pct;
};
constexpr uint8_t kSteeringWireSize = 2;
constexpr int8_t kSteeringMaxPct = 100;

// GET_STATUS ACK body.
struct GL_WIRE StatusWire {
    uint8_t state;        // DeviceState
    uint8_t fault_event;  // EventCode of the active fault, 0 = none
    uint32_t uptime_ms;
    uint16_t rx_frames_ok;
    uint16_t rx_frames_bad;
};
constexpr uint8_t kStatusWireSize = 10;

// PING payload (0..16 echo bytes).
struct GL_WIRE PingWire {
    uint8_t len;
    uint8_t echo[kPingMaxEcho];
};
// PING ACK body: uptime then the echo bytes.
struct GL_WIRE PingAckWire {
    uint32_t uptime_ms;
    uint8_t len;
    uint8_t echo[kPingMaxEcho];
};

// HELLO payload and HELLO_REQUEST ACK body.
struct GL_WIRE HelloBody {
    uint8_t proto_major;
    uint8_t proto_minor;
    uint16_t fw_version;  // major << 8 | minor
    uint16_t robot_id;
    uint16_t boot_counter;
    uint8_t reset_cause;    // ResetCause
    uint8_t flags;          // kHelloFlag*
    uint16_t capabilities;  // kCap*
    uint8_t max_payload;
};
constexpr uint8_t kHelloBodySize = 13;

struct GL_WIRE TelemetryWire {
    uint32_t t_ms;        // since boot
    uint8_t state;        // DeviceState
    int16_t current_dma;  // 0.1 mA
    uint16_t bus_mv;
    int32_t charge_uas;  // micro-amp-seconds since trial start
    int32_t energy_uj;   // micro-joules since trial start
    uint16_t cycles_done;
    uint16_t servo_us[kServoChannels];
};
constexpr uint8_t kTelemetryWireSize = 37;

// TRIAL_DONE payload and GET_TRIAL_RESULT ACK body.
struct GL_WIRE TrialDoneWire {
    uint32_t duration_ms;
    int32_t charge_uas;
    int32_t energy_uj;
    uint16_t cycles_done;
    uint8_t end_reason;  // EndReason
    uint16_t samples;    // current samples integrated
};
constexpr uint8_t kTrialDoneWireSize = 17;

struct GL_WIRE EventWire {
    uint8_t code;    // EventCode
    uint8_t detail;  // parameter index for bad_parameter, else 0
    uint16_t value;
};
constexpr uint8_t kEventWireSize = 4;

struct GL_WIRE NackWire {
    uint8_t acked_type;
    uint8_t code;         // NackCode
    uint8_t param_index;  // kParamNone when not about one parameter
};
constexpr uint8_t kNackWireSize = 3;

// HoldPoseWire::value[i] by its meaning in mode 0 (hold_foot_x(w, leg) = x), read and assigned
// through the struct: value[] is at offset 1, so a reference to an element would be misaligned.
class HoldValue {
public:
    HoldValue(HoldPoseWire& w, uint8_t i) : w_(w), i_(i) {}
    operator int16_t() const { return w_.value[i_]; }
    HoldValue& operator=(int16_t v) {
        w_.value[i_] = v;
        return *this;
    }

private:
    HoldPoseWire& w_;
    uint8_t i_;
};
inline HoldValue hold_foot_x(HoldPoseWire& w, uint8_t leg) { return {w, static_cast<uint8_t>(2 * leg)}; }
inline HoldValue hold_foot_y(HoldPoseWire& w, uint8_t leg) { return {w, static_cast<uint8_t>(2 * leg + 1)}; }
inline HoldValue hold_back(HoldPoseWire& w) { return {w, 8}; }

// Commands without payload, as distinct types so that encode/decode overload on them.
struct HelloRequest {};
struct GetGait {};
struct GetGeometry {};
struct SaveCalibration {};
struct Stop {};
struct GetStatus {};
struct GetTrialResult {};
struct ClearFault {};
struct Limp {};

// ---- Field (de)serialisation, shared by messages and ACK bodies ----------------------------
// Each write() puts the struct's wire bytes whole, or writes nothing and fails the Writer (no
// room, or an echo longer than kPingMaxEcho).
void write(Writer& w, const GaitWire& x);
void write(Writer& w, const ServoCalWire& x);
void write(Writer& w, const ServoIndexWire& x);
void write(Writer& w, const GeometryWire& x);
void write(Writer& w, const LinkConfigWire& x);
void write(Writer& w, const HoldPoseWire& x);
void write(Writer& w, const StartTrialWire& x);
void write(Writer& w, const SteeringWire& x);
void write(Writer& w, const StatusWire& x);
void write(Writer& w, const PingWire& x);  // writes only the len echo bytes
void write(Writer& w, const PingAckWire& x);
void write(Writer& w, const HelloBody& x);
void write(Writer& w, const TelemetryWire& x);
void write(Writer& w, const TrialDoneWire& x);
void write(Writer& w, const EventWire& x);
void write(Writer& w, const NackWire& x);
// Each read() consumes exactly the struct's fields and stores them all, or returns false and
// leaves x untouched (then a Reader that ran short has failed); the caller checks at_end().
// PingWire/PingAckWire take all remaining bytes as echo (false if more than 16).
bool read(Reader& r, GaitWire& x);
bool read(Reader& r, ServoCalWire& x);
bool read(Reader& r, ServoIndexWire& x);
bool read(Reader& r, GeometryWire& x);
bool read(Reader& r, LinkConfigWire& x);
bool read(Reader& r, HoldPoseWire& x);
bool read(Reader& r, StartTrialWire& x);
bool read(Reader& r, SteeringWire& x);
bool read(Reader& r, StatusWire& x);
bool read(Reader& r, PingWire& x);
bool read(Reader& r, PingAckWire& x);
bool read(Reader& r, HelloBody& x);
bool read(Reader& r, TelemetryWire& x);
bool read(Reader& r, TrialDoneWire& x);
bool read(Reader& r, EventWire& x);
bool read(Reader& r, NackWire& x);

// The wire bytes of a record on their own, without a Writer or Reader (the EEPROM calibration
// record is made of them): exactly kGeometryWireSize / kServoCalWireSize bytes.
void to_wire(const GeometryWire& x, uint8_t* out);
void to_wire(const ServoCalWire& x, uint8_t* out);
void from_wire(const uint8_t* in, GeometryWire& x);
void from_wire(const uint8_t* in, ServoCalWire& x);

// ---- Whole messages ------------------------------------------------------------------------
// Commands (host -> device).
bool encode(const HelloRequest&, Frame& f, uint8_t seq);
bool encode(const PingWire& x, Frame& f, uint8_t seq);  // PING
bool encode(const GaitWire& x, Frame& f, uint8_t seq);  // SET_GAIT
bool encode(const GetGait&, Frame& f, uint8_t seq);
bool encode(const ServoCalWire& x, Frame& f, uint8_t seq);    // SET_SERVO_CAL
bool encode(const ServoIndexWire& x, Frame& f, uint8_t seq);  // GET_SERVO_CAL
bool encode(const GeometryWire& x, Frame& f, uint8_t seq);    // SET_GEOMETRY
bool encode(const GetGeometry&, Frame& f, uint8_t seq);
bool encode(const SaveCalibration&, Frame& f, uint8_t seq);
bool encode(const LinkConfigWire& x, Frame& f, uint8_t seq);  // SET_LINK_CONFIG
bool encode(const HoldPoseWire& x, Frame& f, uint8_t seq);    // HOLD_POSE
bool encode(const StartTrialWire& x, Frame& f, uint8_t seq);  // START_TRIAL
bool encode(const Stop&, Frame& f, uint8_t seq);
bool encode(const GetStatus&, Frame& f, uint8_t seq);
bool encode(const GetTrialResult&, Frame& f, uint8_t seq);
bool encode(const ClearFault&, Frame& f, uint8_t seq);
bool encode(const SteeringWire& x, Frame& f, uint8_t seq);  // SET_STEERING
bool encode(const Limp&, Frame& f, uint8_t seq);
// Device -> host.
bool encode(const HelloBody& x, Frame& f, uint8_t seq);      // HELLO
bool encode(const TelemetryWire& x, Frame& f, uint8_t seq);  // TELEMETRY
bool encode(const TrialDoneWire& x, Frame& f, uint8_t seq);  // TRIAL_DONE
bool encode(const EventWire& x, Frame& f, uint8_t seq);      // EVENT
bool encode(const NackWire& x, Frame& f, uint8_t seq);       // NACK

bool decode(const Frame& f, HelloRequest& x);
bool decode(const Frame& f, PingWire& x);
bool decode(const Frame& f, GaitWire& x);
bool decode(const Frame& f, GetGait& x);
bool decode(const Frame& f, ServoCalWire& x);
bool decode(const Frame& f, ServoIndexWire& x);
bool decode(const Frame& f, GeometryWire& x);
bool decode(const Frame& f, GetGeometry& x);
bool decode(const Frame& f, SaveCalibration& x);
bool decode(const Frame& f, LinkConfigWire& x);
bool decode(const Frame& f, HoldPoseWire& x);
bool decode(const Frame& f, StartTrialWire& x);
bool decode(const Frame& f, Stop& x);
bool decode(const Frame& f, GetStatus& x);
bool decode(const Frame& f, GetTrialResult& x);
bool decode(const Frame& f, ClearFault& x);
bool decode(const Frame& f, SteeringWire& x);
bool decode(const Frame& f, Limp& x);
bool decode(const Frame& f, HelloBody& x);
bool decode(const Frame& f, TelemetryWire& x);
bool decode(const Frame& f, TrialDoneWire& x);
bool decode(const Frame& f, EventWire& x);
bool decode(const Frame& f, NackWire& x);

// The body of any command, for a receiver that decodes before it dispatches: the member that
// f.type names (none for the commands without a body).
union CommandBody {
    PingWire ping;
    GaitWire gait;
    ServoCalWire servo_cal;
    ServoIndexWire servo_index;
    GeometryWire geometry;
    LinkConfigWire link_config;
    HoldPoseWire hold_pose;
    StartTrialWire start_trial;
    SteeringWire steering;
};
// The command f into that member of body, as decode(f, member) does (for a command without a
// body, decode_empty(f, f.type)). False, body untouched, when f is not a command or its length is
// not the command's.
bool decode_command(const Frame& f, CommandBody& body);
// is_command and decode_command in one look-up of the type, for a receiver that answers the two
// failures differently: not_command (body untouched), bad_length (a command whose length is not
// its own; body untouched) or decoded.
enum class CommandDecode : uint8_t { decoded, bad_length, not_command };
CommandDecode decode_command_status(const Frame& f, CommandBody& body);
// The same with the command's place among the commands (kCommandTypes, the catalogue's order) for
// decoded, a dense value a receiver can switch on: command_index(f.type); else kBadLength or
// kNotCommand.
constexpr uint8_t kCommandTypes[] = {kHelloRequest, kPing,        kSetGait,     kGetGait,         kSetServoCal,
                                     kGetServoCal,  kSetGeometry, kGetGeometry, kSaveCalibration, kSetLinkConfig,
                                     kHoldPose,     kStartTrial,  kStop,        kGetStatus,       kGetTrialResult,
                                     kClearFault,   kSetSteering, kLimp};
constexpr uint8_t kCommandCount = sizeof kCommandTypes / sizeof kCommandTypes[0];
constexpr uint8_t kBadLength = 0xFE;
constexpr uint8_t kNotCommand = 0xFF;
constexpr uint8_t command_index(uint8_t type, uint8_t i = 0) {
    return i == kCommandCount         ? kNotCommand
           : kCommandTypes[i] == type ? i
                                      : command_index(type, static_cast<uint8_t>(i + 1));
}
uint8_t decode_command_index(const Frame& f, CommandBody& body);

// Any command without payload (e.g. kStop): true when f is that type with an empty payload.
bool encode_empty(uint8_t type, Frame& f, uint8_t seq);
bool decode_empty(const Frame& f, uint8_t type);

// ---- ACK / NACK ----------------------------------------------------------------------------
// ACK payload = [acked_type][body]; body_len <= kMaxAckBody. body may be null when body_len = 0.
bool encode_ack(uint8_t acked_type, const uint8_t* body, uint8_t body_len, Frame& f, uint8_t seq);
// On success body points into f.payload (valid as long as f is).
bool decode_ack(const Frame& f, uint8_t& acked_type, const uint8_t*& body, uint8_t& body_len);

// Typed ACK bodies; the acked type is implied by the body type:
//  HelloBody -> HELLO_REQUEST, PingAckWire -> PING, GaitWire -> GET_GAIT,
//  ServoCalWire -> GET_SERVO_CAL, GeometryWire -> GET_GEOMETRY, StatusWire -> GET_STATUS,
//  TrialDoneWire -> GET_TRIAL_RESULT.
// decode_ack(f, x) checks that f is an ACK of that command with exactly that body length.
bool encode_ack(const HelloBody& x, Frame& f, uint8_t seq);
bool encode_ack(const PingAckWire& x, Frame& f, uint8_t seq);
bool encode_ack(const GaitWire& x, Frame& f, uint8_t seq);
bool encode_ack(const ServoCalWire& x, Frame& f, uint8_t seq);
bool encode_ack(const GeometryWire& x, Frame& f, uint8_t seq);
bool encode_ack(const StatusWire& x, Frame& f, uint8_t seq);
bool encode_ack(const TrialDoneWire& x, Frame& f, uint8_t seq);
bool decode_ack(const Frame& f, HelloBody& x);
bool decode_ack(const Frame& f, PingAckWire& x);
bool decode_ack(const Frame& f, GaitWire& x);
bool decode_ack(const Frame& f, ServoCalWire& x);
bool decode_ack(const Frame& f, GeometryWire& x);
bool decode_ack(const Frame& f, StatusWire& x);
bool decode_ack(const Frame& f, TrialDoneWire& x);

// ---- One encode call for several messages ---------------------------------------------------
// A body together with the record of the message that carries it, for a sender that encodes
// several kinds through one call (the firmware answers every GET_* through one routine, and sends
// its own messages through another). Made only by outgoing() and outgoing_ack(), so a body always
// goes out as its own message: encode(outgoing(x), f, seq) is encode(x, f, seq), and
// encode(outgoing_ack(x), f, seq) is encode_ack(x, f, seq).
namespace detail {
using MessageRecord = uint16_t;  // frame type or acked command, layout, ACK bit (messages.cpp)
}  // namespace detail
struct Outgoing {
    const void* body;
    detail::MessageRecord record;
};
Outgoing outgoing(const HelloBody& x);      // HELLO
Outgoing outgoing(const TelemetryWire& x);  // TELEMETRY
Outgoing outgoing(const TrialDoneWire& x);  // TRIAL_DONE
Outgoing outgoing(const EventWire& x);      // EVENT
Outgoing outgoing_ack(const HelloBody& x);
Outgoing outgoing_ack(const PingAckWire& x);
Outgoing outgoing_ack(const GaitWire& x);
Outgoing outgoing_ack(const ServoCalWire& x);
Outgoing outgoing_ack(const GeometryWire& x);
Outgoing outgoing_ack(const StatusWire& x);
Outgoing outgoing_ack(const TrialDoneWire& x);
bool encode(Outgoing m, Frame& f, uint8_t seq);

// Builds the NACK answering a command: encode(NackWire{acked_type, code, param_index}, f, seq),
// its three bytes written straight into the frame.
inline bool encode_nack(uint8_t acked_type, NackCode code, uint8_t param_index, Frame& f, uint8_t seq) {
    static_assert(kNackWireSize == 3, "acked_type, code, param_index");
    f.type = kNack;
    f.seq = seq;
    f.payload[0] = acked_type;
    f.payload[1] = static_cast<uint8_t>(code);
    f.payload[2] = param_index;
    f.len = kNackWireSize;
    return true;
}

// ---- Names for logs ("?" for values not defined here) ----------------------------------------
const char* type_name(uint8_t type);          // e.g. "SET_GAIT"
const char* nack_name(uint8_t code);          // e.g. "bad_parameter"
const char* event_name(uint8_t code);         // e.g. "over_current"
const char* end_reason_name(uint8_t reason);  // e.g. "stopped_by_host"
const char* state_name(uint8_t state);        // e.g. "running_trial"
const char* reset_cause_name(uint8_t cause);  // e.g. "brown_out"
const char* param_name(uint8_t index);        // e.g. "psi2", "L", "path", "none"

}  // namespace proto
}  // namespace gl
