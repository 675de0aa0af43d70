#include "protocol/messages.h"

namespace gl {
namespace proto {

// ---- Field (de)serialisation ------------------------------------------------------------------

void write(Writer& w, const GaitWire& x) {
    w.u16(x.period_ms);
    for (uint8_t i = 0; i < 5; ++i) w.u16(x.phase[i]);
    for (uint8_t i = 0; i < 5; ++i) w.u16(x.duty[i]);
    w.u16(x.stride_cmm);
}
bool read(Reader& r, GaitWire& x) {
    r.u16(x.period_ms);
    for (uint8_t i = 0; i < 5; ++i) r.u16(x.phase[i]);
    for (uint8_t i = 0; i < 5; ++i) r.u16(x.duty[i]);
    r.u16(x.stride_cmm);
    return r.ok();
}

void write(Writer& w, const ServoCalWire& x) {
    w.u8(x.index);
    w.u16(x.centre_us);
    w.i8(x.direction);
    w.u16(x.scale_dus_per_rad);
    w.i16(x.zero_cdeg);
    w.u16(x.min_us);
    w.u16(x.max_us);
}
bool read(Reader& r, ServoCalWire& x) {
    r.u8(x.index);
    r.u16(x.centre_us);
    r.i8(x.direction);
    r.u16(x.scale_dus_per_rad);
    r.i16(x.zero_cdeg);
    r.u16(x.min_us);
    r.u16(x.max_us);
    return r.ok();
}

void write(Writer& w, const ServoIndexWire& x) { w.u8(x.index); }
bool read(Reader& r, ServoIndexWire& x) { return r.u8(x.index); }

void write(Writer& w, const GeometryWire& x) {
    w.u16(x.robot_id);
    w.u16(x.axis_separation_cmm);
    w.u16(x.crank_cmm);
    w.u16(x.distal_cmm);
    w.u16(x.singularity_margin_cdeg);
    w.u16(x.stance_height_cmm);
    w.u16(x.swing_height_cmm);
    w.i16(x.x_offset_cmm);
    w.u16(x.back_amplitude_cdeg);
    w.u16(x.max_slew_deg_s);
}
bool read(Reader& r, GeometryWire& x) {
    r.u16(x.robot_id);
    r.u16(x.axis_separation_cmm);
    r.u16(x.crank_cmm);
    r.u16(x.distal_cmm);
    r.u16(x.singularity_margin_cdeg);
    r.u16(x.stance_height_cmm);
    r.u16(x.swing_height_cmm);
    r.i16(x.x_offset_cmm);
    r.u16(x.back_amplitude_cdeg);
    r.u16(x.max_slew_deg_s);
    return r.ok();
}

void write(Writer& w, const LinkConfigWire& x) {
    w.u16(x.failsafe_timeout_ms);
    w.u16(x.telemetry_period_ms);
}
bool read(Reader& r, LinkConfigWire& x) {
    r.u16(x.failsafe_timeout_ms);
    r.u16(x.telemetry_period_ms);
    return r.ok();
}

void write(Writer& w, const HoldPoseWire& x) {
    w.u8(x.mode);
    for (uint8_t i = 0; i < 9; ++i) w.i16(x.value[i]);
}
bool read(Reader& r, HoldPoseWire& x) {
    r.u8(x.mode);
    for (uint8_t i = 0; i < 9; ++i) r.i16(x.value[i]);
    return r.ok();
}

void write(Writer& w, const StartTrialWire& x) {
    w.u16(x.cycles);
    w.i8(x.direction);
}
bool read(Reader& r, StartTrialWire& x) {
    r.u16(x.cycles);
    r.i8(x.direction);
    return r.ok();
}

void write(Writer& w, const StatusWire& x) {
    w.u8(x.state);
    w.u8(x.fault_event);
    w.u32(x.uptime_ms);
    w.u16(x.rx_frames_ok);
    w.u16(x.rx_frames_bad);
}
bool read(Reader& r, StatusWire& x) {
    r.u8(x.state);
    r.u8(x.fault_event);
    r.u32(x.uptime_ms);
    r.u16(x.rx_frames_ok);
    r.u16(x.rx_frames_bad);
    return r.ok();
}

void write(Writer& w, const PingWire& x) {
    if (x.len > kPingMaxEcho) {
        w.fail();
        return;
    }
    w.bytes(x.echo, x.len);
}
bool read(Reader& r, PingWire& x) {
    const size_t n = r.remaining();
    if (n > kPingMaxEcho) return false;
    x.len = static_cast<uint8_t>(n);
    return r.bytes(x.echo, n);
}

void write(Writer& w, const PingAckWire& x) {
    w.u32(x.uptime_ms);
    if (x.len > kPingMaxEcho) {
        w.fail();
        return;
    }
    w.bytes(x.echo, x.len);
}
bool read(Reader& r, PingAckWire& x) {
    if (!r.u32(x.uptime_ms)) return false;
    const size_t n = r.remaining();
    if (n > kPingMaxEcho) return false;
    x.len = static_cast<uint8_t>(n);
    return r.bytes(x.echo, n);
}

void write(Writer& w, const HelloBody& x) {
    w.u8(x.proto_major);
    w.u8(x.proto_minor);
    w.u16(x.fw_version);
    w.u16(x.robot_id);
    w.u16(x.boot_counter);
    w.u8(x.reset_cause);
    w.u8(x.flags);
    w.u16(x.capabilities);
    w.u8(x.max_payload);
}
bool read(Reader& r, HelloBody& x) {
    r.u8(x.proto_major);
    r.u8(x.proto_minor);
    r.u16(x.fw_version);
    r.u16(x.robot_id);
    r.u16(x.boot_counter);
    r.u8(x.reset_cause);
    r.u8(x.flags);
    r.u16(x.capabilities);
    r.u8(x.max_payload);
    return r.ok();
}

void write(Writer& w, const TelemetryWire& x) {
    w.u32(x.t_ms);
    w.u8(x.state);
    w.i16(x.current_dma);
    w.u16(x.bus_mv);
    w.i32(x.charge_uas);
    w.i32(x.energy_uj);
    w.u16(x.cycles_done);
    for (uint8_t i = 0; i < kServoChannels; ++i) w.u16(x.servo_us[i]);
}
bool read(Reader& r, TelemetryWire& x) {
    r.u32(x.t_ms);
    r.u8(x.state);
    r.i16(x.current_dma);
    r.u16(x.bus_mv);
    r.i32(x.charge_uas);
    r.i32(x.energy_uj);
    r.u16(x.cycles_done);
    for (uint8_t i = 0; i < kServoChannels; ++i) r.u16(x.servo_us[i]);
    return r.ok();
}

void write(Writer& w, const TrialDoneWire& x) {
    w.u32(x.duration_ms);
    w.i32(x.charge_uas);
    w.i32(x.energy_uj);
    w.u16(x.cycles_done);
    w.u8(x.end_reason);
    w.u16(x.samples);
}
bool read(Reader& r, TrialDoneWire& x) {
    r.u32(x.duration_ms);
    r.i32(x.charge_uas);
    r.i32(x.energy_uj);
    r.u16(x.cycles_done);
    r.u8(x.end_reason);
    r.u16(x.samples);
    return r.ok();
}

void write(Writer& w, const EventWire& x) {
    w.u8(x.code);
    w.u8(x.detail);
    w.u16(x.value);
}
bool read(Reader& r, EventWire& x) {
    r.u8(x.code);
    r.u8(x.detail);
    r.u16(x.value);
    return r.ok();
}

void write(Writer& w, const NackWire& x) {
    w.u8(x.acked_type);
    w.u8(x.code);
    w.u8(x.param_index);
}
bool read(Reader& r, NackWire& x) {
    r.u8(x.acked_type);
    r.u8(x.code);
    r.u8(x.param_index);
    return r.ok();
}

// ---- Whole messages -------------------------------------------------------------------------

namespace {

// The per-message functions below are thin wrappers around these non-template cores, so that
// each message costs only a few instructions of flash on the ATmega328P (the templates used
// before cost ~130 bytes per message). The lengths are checked before any field is read, so a
// read into the caller's struct cannot fail halfway and x is left untouched on failure.
using WriteFn = void (*)(Writer&, const void*);
using ReadFn = bool (*)(Reader&, void*);

template <class T>
void write_erased(Writer& w, const void* x) { write(w, *static_cast<const T*>(x)); }
template <class T>
bool read_erased(Reader& r, void* x) { return read(r, *static_cast<T*>(x)); }

bool encode_with(uint8_t type, WriteFn fn, const void* x, Frame& f, uint8_t seq) {
    f.type = type;
    f.seq = seq;
    Writer w(f.payload, kMaxPayload);
    fn(w, x);
    f.len = static_cast<uint8_t>(w.size());
    return w.ok();
}

bool decode_with(uint8_t type, const Frame& f, uint8_t min_len, uint8_t max_len, ReadFn fn,
                 void* x) {
    if (f.type != type || f.len < min_len || f.len > max_len) return false;
    Reader r(f.payload, f.len);
    return fn(r, x) && r.at_end();
}

bool encode_ack_with(uint8_t acked_type, WriteFn fn, const void* x, Frame& f, uint8_t seq) {
    f.type = kAck;
    f.seq = seq;
    f.payload[0] = acked_type;
    Writer w(f.payload + 1, kMaxAckBody);
    fn(w, x);
    f.len = static_cast<uint8_t>(1 + w.size());
    return w.ok();
}

bool decode_ack_with(uint8_t acked_type, const Frame& f, uint8_t min_len, uint8_t max_len,
                     ReadFn fn, void* x) {
    if (f.type != kAck || f.len < 1 || f.len > kMaxPayload || f.payload[0] != acked_type) {
        return false;
    }
    const uint8_t body_len = static_cast<uint8_t>(f.len - 1);
    if (body_len < min_len || body_len > max_len) return false;
    Reader r(f.payload + 1, body_len);
    return fn(r, x) && r.at_end();
}

template <class T>
bool encode_as(uint8_t type, const T& x, Frame& f, uint8_t seq) {
    return encode_with(type, &write_erased<T>, &x, f, seq);
}
template <class T>
bool decode_as(uint8_t type, const Frame& f, T& x, uint8_t size) {
    return decode_with(type, f, size, size, &read_erased<T>, &x);
}
template <class T>
bool encode_ack_as(uint8_t acked_type, const T& x, Frame& f, uint8_t seq) {
    return encode_ack_with(acked_type, &write_erased<T>, &x, f, seq);
}
template <class T>
bool decode_ack_as(uint8_t acked_type, const Frame& f, T& x, uint8_t size) {
    return decode_ack_with(acked_type, f, size, size, &read_erased<T>, &x);
}

}  // namespace

bool is_command(uint8_t type) {
    switch (type) {
        case kHelloRequest: case kPing: case kSetGait: case kGetGait: case kSetServoCal:
        case kGetServoCal: case kSetGeometry: case kGetGeometry: case kSaveCalibration:
        case kSetLinkConfig: case kHoldPose: case kStartTrial: case kStop: case kGetStatus:
        case kGetTrialResult: case kClearFault:
            return true;
        default:
            return false;
    }
}

bool encode_empty(uint8_t type, Frame& f, uint8_t seq) {
    f.type = type;
    f.seq = seq;
    f.len = 0;
    return true;
}
bool decode_empty(const Frame& f, uint8_t type) { return f.type == type && f.len == 0; }

bool encode(const HelloRequest&, Frame& f, uint8_t seq) { return encode_empty(kHelloRequest, f, seq); }
bool encode(const PingWire& x, Frame& f, uint8_t seq) { return encode_as(kPing, x, f, seq); }
bool encode(const GaitWire& x, Frame& f, uint8_t seq) { return encode_as(kSetGait, x, f, seq); }
bool encode(const GetGait&, Frame& f, uint8_t seq) { return encode_empty(kGetGait, f, seq); }
bool encode(const ServoCalWire& x, Frame& f, uint8_t seq) { return encode_as(kSetServoCal, x, f, seq); }
bool encode(const ServoIndexWire& x, Frame& f, uint8_t seq) { return encode_as(kGetServoCal, x, f, seq); }
bool encode(const GeometryWire& x, Frame& f, uint8_t seq) { return encode_as(kSetGeometry, x, f, seq); }
bool encode(const GetGeometry&, Frame& f, uint8_t seq) { return encode_empty(kGetGeometry, f, seq); }
bool encode(const SaveCalibration&, Frame& f, uint8_t seq) { return encode_empty(kSaveCalibration, f, seq); }
bool encode(const LinkConfigWire& x, Frame& f, uint8_t seq) { return encode_as(kSetLinkConfig, x, f, seq); }
bool encode(const HoldPoseWire& x, Frame& f, uint8_t seq) { return encode_as(kHoldPose, x, f, seq); }
bool encode(const StartTrialWire& x, Frame& f, uint8_t seq) { return encode_as(kStartTrial, x, f, seq); }
bool encode(const Stop&, Frame& f, uint8_t seq) { return encode_empty(kStop, f, seq); }
bool encode(const GetStatus&, Frame& f, uint8_t seq) { return encode_empty(kGetStatus, f, seq); }
bool encode(const GetTrialResult&, Frame& f, uint8_t seq) { return encode_empty(kGetTrialResult, f, seq); }
bool encode(const ClearFault&, Frame& f, uint8_t seq) { return encode_empty(kClearFault, f, seq); }
bool encode(const HelloBody& x, Frame& f, uint8_t seq) { return encode_as(kHello, x, f, seq); }
bool encode(const TelemetryWire& x, Frame& f, uint8_t seq) { return encode_as(kTelemetry, x, f, seq); }
bool encode(const TrialDoneWire& x, Frame& f, uint8_t seq) { return encode_as(kTrialDone, x, f, seq); }
bool encode(const EventWire& x, Frame& f, uint8_t seq) { return encode_as(kEvent, x, f, seq); }
bool encode(const NackWire& x, Frame& f, uint8_t seq) { return encode_as(kNack, x, f, seq); }

bool decode(const Frame& f, HelloRequest&) { return decode_empty(f, kHelloRequest); }
bool decode(const Frame& f, PingWire& x) { return decode_with(kPing, f, 0, kPingMaxEcho, &read_erased<PingWire>, &x); }
bool decode(const Frame& f, GaitWire& x) { return decode_as(kSetGait, f, x, kGaitWireSize); }
bool decode(const Frame& f, GetGait&) { return decode_empty(f, kGetGait); }
bool decode(const Frame& f, ServoCalWire& x) { return decode_as(kSetServoCal, f, x, kServoCalWireSize); }
bool decode(const Frame& f, ServoIndexWire& x) { return decode_as(kGetServoCal, f, x, kServoIndexWireSize); }
bool decode(const Frame& f, GeometryWire& x) { return decode_as(kSetGeometry, f, x, kGeometryWireSize); }
bool decode(const Frame& f, GetGeometry&) { return decode_empty(f, kGetGeometry); }
bool decode(const Frame& f, SaveCalibration&) { return decode_empty(f, kSaveCalibration); }
bool decode(const Frame& f, LinkConfigWire& x) { return decode_as(kSetLinkConfig, f, x, kLinkConfigWireSize); }
bool decode(const Frame& f, HoldPoseWire& x) { return decode_as(kHoldPose, f, x, kHoldPoseWireSize); }
bool decode(const Frame& f, StartTrialWire& x) { return decode_as(kStartTrial, f, x, kStartTrialWireSize); }
bool decode(const Frame& f, Stop&) { return decode_empty(f, kStop); }
bool decode(const Frame& f, GetStatus&) { return decode_empty(f, kGetStatus); }
bool decode(const Frame& f, GetTrialResult&) { return decode_empty(f, kGetTrialResult); }
bool decode(const Frame& f, ClearFault&) { return decode_empty(f, kClearFault); }
bool decode(const Frame& f, HelloBody& x) { return decode_as(kHello, f, x, kHelloBodySize); }
bool decode(const Frame& f, TelemetryWire& x) { return decode_as(kTelemetry, f, x, kTelemetryWireSize); }
bool decode(const Frame& f, TrialDoneWire& x) { return decode_as(kTrialDone, f, x, kTrialDoneWireSize); }
bool decode(const Frame& f, EventWire& x) { return decode_as(kEvent, f, x, kEventWireSize); }
bool decode(const Frame& f, NackWire& x) { return decode_as(kNack, f, x, kNackWireSize); }

// ---- ACK ------------------------------------------------------------------------------------

bool encode_ack(uint8_t acked_type, const uint8_t* body, uint8_t body_len, Frame& f, uint8_t seq) {
    if (body_len > kMaxAckBody || (body_len != 0 && body == nullptr)) return false;
    f.type = kAck;
    f.seq = seq;
    f.payload[0] = acked_type;
    for (uint8_t i = 0; i < body_len; ++i) f.payload[1 + i] = body[i];
    f.len = static_cast<uint8_t>(1 + body_len);
    return true;
}

bool decode_ack(const Frame& f, uint8_t& acked_type, const uint8_t*& body, uint8_t& body_len) {
    if (f.type != kAck || f.len < 1 || f.len > kMaxPayload) return false;
    acked_type = f.payload[0];
    body = f.payload + 1;
    body_len = static_cast<uint8_t>(f.len - 1);
    return true;
}

bool encode_ack(const HelloBody& x, Frame& f, uint8_t seq) { return encode_ack_as(kHelloRequest, x, f, seq); }
bool encode_ack(const PingAckWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kPing, x, f, seq); }
bool encode_ack(const GaitWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kGetGait, x, f, seq); }
bool encode_ack(const ServoCalWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kGetServoCal, x, f, seq); }
bool encode_ack(const GeometryWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kGetGeometry, x, f, seq); }
bool encode_ack(const StatusWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kGetStatus, x, f, seq); }
bool encode_ack(const TrialDoneWire& x, Frame& f, uint8_t seq) { return encode_ack_as(kGetTrialResult, x, f, seq); }
bool decode_ack(const Frame& f, HelloBody& x) { return decode_ack_as(kHelloRequest, f, x, kHelloBodySize); }
bool decode_ack(const Frame& f, PingAckWire& x) {
    return decode_ack_with(kPing, f, 4, 4 + kPingMaxEcho, &read_erased<PingAckWire>, &x);
}
bool decode_ack(const Frame& f, GaitWire& x) { return decode_ack_as(kGetGait, f, x, kGaitWireSize); }
bool decode_ack(const Frame& f, ServoCalWire& x) { return decode_ack_as(kGetServoCal, f, x, kServoCalWireSize); }
bool decode_ack(const Frame& f, GeometryWire& x) { return decode_ack_as(kGetGeometry, f, x, kGeometryWireSize); }
bool decode_ack(const Frame& f, StatusWire& x) { return decode_ack_as(kGetStatus, f, x, kStatusWireSize); }
bool decode_ack(const Frame& f, TrialDoneWire& x) { return decode_ack_as(kGetTrialResult, f, x, kTrialDoneWireSize); }

}  // namespace proto
}  // namespace gl
