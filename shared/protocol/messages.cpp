// The codec of the message catalogue, one source for the MCU and the host. Every payload struct
// is its own wire image (messages.h: packed, little-endian, fields in wire order), so a body is a
// copy of the struct's bytes. What a copy needs is one byte, the body's layout: the number of
// fixed bytes, and whether an echo (a length byte, then that many bytes, at most kPingMaxEcho)
// follows them. A message's record adds the frame type (or, for an ACK body, the acked command)
// in a 16-bit value that the compiler makes an immediate at every use: no table is read at run
// time except the list of commands.
#include "protocol/messages.h"

// The one target difference: the list of commands (kCommands below), the only table read at run
// time, stays in flash on the AVR and is read with LPM (as initialised data it would be copied
// into the 2 KB of RAM at start-up).
#if defined(__AVR__)
#include <avr/pgmspace.h>
#define GL_PROTO_FLASH PROGMEM
#define GL_PROTO_READ_WORD(p) pgm_read_word(p)
#else
#define GL_PROTO_FLASH
#define GL_PROTO_READ_WORD(p) (*(p))
#endif

namespace gl {
namespace proto {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "a struct's bytes are its body only on a little-endian target, as the wire is");

namespace {

using Message = detail::MessageRecord;
inline Message load(const Message* m) { return GL_PROTO_READ_WORD(m); }

// ---- Layouts --------------------------------------------------------------------------------
// The number of fixed bytes (bits 0..6), kEcho when a length byte and up to kPingMaxEcho bytes
// follow them (in the struct: the length byte, then the echo array, last).
using Layout = uint8_t;
constexpr Layout kEcho = 0x80;
constexpr uint8_t fixed_of(Layout t) { return t & static_cast<uint8_t>(~kEcho); }
uint8_t min_body(Layout t) { return fixed_of(t); }
uint8_t max_body(Layout t) { return static_cast<uint8_t>(fixed_of(t) + (t & kEcho ? kPingMaxEcho : 0)); }

// A struct without an echo: all its bytes, as many as the protocol documents (kSize).
template <class T, uint8_t kSize>
constexpr Layout fixed_layout() {
    static_assert(sizeof(T) == kSize, "a wire struct is exactly its wire bytes (no padding)");
    static_assert(kSize <= kMaxAckBody, "a body fits any frame, an ACK's included");
    return kSize;
}
// A struct that ends in an echo: its fixed bytes, then len, then echo[kPingMaxEcho].
template <class T>
constexpr Layout echo_layout() {
    static_assert(offsetof(T, echo) == offsetof(T, len) + 1 && sizeof(T::echo) == kPingMaxEcho &&
                      sizeof(T) == offsetof(T, echo) + kPingMaxEcho,
                  "an echo is a length byte, then its bytes, last in the struct");
    static_assert(offsetof(T, len) + kPingMaxEcho <= kMaxAckBody, "a body fits any frame, an ACK's included");
    return static_cast<Layout>(offsetof(T, len) | kEcho);
}

constexpr Layout kNoBody = 0;
constexpr Layout kGaitBody = fixed_layout<GaitWire, kGaitWireSize>();
constexpr Layout kServoCalBody = fixed_layout<ServoCalWire, kServoCalWireSize>();
constexpr Layout kServoIndexBody = fixed_layout<ServoIndexWire, kServoIndexWireSize>();
constexpr Layout kGeometryBody = fixed_layout<GeometryWire, kGeometryWireSize>();
constexpr Layout kLinkConfigBody = fixed_layout<LinkConfigWire, kLinkConfigWireSize>();
constexpr Layout kHoldPoseBody = fixed_layout<HoldPoseWire, kHoldPoseWireSize>();
constexpr Layout kStartTrialBody = fixed_layout<StartTrialWire, kStartTrialWireSize>();
constexpr Layout kSteeringBody = fixed_layout<SteeringWire, kSteeringWireSize>();
constexpr Layout kStatusBody = fixed_layout<StatusWire, kStatusWireSize>();
constexpr Layout kPingBody = echo_layout<PingWire>();
constexpr Layout kPingAckBody = echo_layout<PingAckWire>();
constexpr Layout kHelloBody = fixed_layout<HelloBody, kHelloBodySize>();
constexpr Layout kTelemetryBody = fixed_layout<TelemetryWire, kTelemetryWireSize>();
constexpr Layout kTrialDoneBody = fixed_layout<TrialDoneWire, kTrialDoneWireSize>();
constexpr Layout kEventBody = fixed_layout<EventWire, kEventWireSize>();
constexpr Layout kNackBody = fixed_layout<NackWire, kNackWireSize>();
static_assert(kPingBody == kEcho && kPingAckBody == (4 | kEcho), "PING: the echo; its ACK: uptime, the echo");

// put_body's result: the body's length, with this bit set when x cannot be sent (an echo longer
// than kPingMaxEcho; then only the fixed bytes are written).
constexpr uint8_t kBodyFailed = 0x80;
static_assert(kMaxPayload < kBodyFailed, "a body's length leaves kBodyFailed clear");

// The body of x into out, which has room for max_body(t) bytes. One byte loop that steps over the
// echo's length byte in the struct (a body without an echo is exactly n bytes, so the step is
// never reached): a leaf function, without memcpy calls and the registers they make it save.
uint8_t put_body(uint8_t* out, const void* x, Layout t) {
    const uint8_t* p = static_cast<const uint8_t*>(x);
    const uint8_t n = fixed_of(t);
    uint8_t end = n;
    uint8_t failed = 0;
    if (t & kEcho) {
        const uint8_t echo = p[n];
        if (echo <= kPingMaxEcho) end = static_cast<uint8_t>(n + echo);
        else failed = kBodyFailed;
    }
    for (uint8_t i = 0; i < end; ++i) {
        if (i == n) ++p;
        *out++ = *p++;
    }
    return static_cast<uint8_t>(end | failed);
}
// A body of len bytes into x, len within [min_body(t), max_body(t)] (checked by the caller).
void get_body(const uint8_t* in, uint8_t len, void* x, Layout t) {
    uint8_t* p = static_cast<uint8_t*>(x);
    const uint8_t n = fixed_of(t);
    if (t & kEcho) p[n] = static_cast<uint8_t>(len - n);
    for (uint8_t i = 0; i < len; ++i) {
        if (i == n) ++p;
        *p++ = *in++;
    }
}

// write() and read(): the same copies through a bounded buffer, whole or not at all.
void write_fields(Writer& w, const void* x, Layout t) {
    uint8_t body[kMaxAckBody];
    const uint8_t r = put_body(body, x, t);
    if (r & kBodyFailed) return w.fail();
    w.bytes(body, r);  // fails the Writer, writing nothing, when r bytes do not fit
}
bool read_fields(Reader& r, void* x, Layout t) {
    const size_t left = r.remaining();
    if ((t & kEcho) && left > max_body(t)) return false;  // longer than the protocol allows
    const uint8_t len = (t & kEcho) && left >= min_body(t) ? static_cast<uint8_t>(left) : min_body(t);
    uint8_t body[kMaxAckBody];
    if (!r.bytes(body, len)) return false;  // ran short: the Reader fails
    get_body(body, len, x, t);
    return true;
}

// ---- Catalogue: which frame carries which layout ------------------------------------------------
//
// One record per message that has a body, so that every encode/decode overload is a single jump
// into the two cores below with one argument more (the overloads are the public API). The low
// byte is the frame type, or the acked command of an ACK body; the high byte the layout, with
// kAckBit set for an ACK body (a layout's fixed size stays below it).
static_assert(sizeof(Message) == 2, "a record is one 16-bit value");
constexpr Layout kAckBit = 0x40;
static_assert(kMaxAckBody < kAckBit && (kAckBit & kEcho) == 0,
              "a layout's fixed size (<= kMaxAckBody) leaves kAckBit clear");
constexpr Message message(uint8_t type, uint8_t acked, Layout layout) {
    return static_cast<Message>(type == kAck ? acked | (layout | kAckBit) << 8 : type | layout << 8);
}
constexpr bool is_ack(Message m) { return (m >> 8) & kAckBit; }
constexpr uint8_t type_of(Message m) { return is_ack(m) ? kAck : static_cast<uint8_t>(m); }
constexpr uint8_t acked_of(Message m) { return static_cast<uint8_t>(m); }
constexpr uint8_t command_type_of(Message m) { return static_cast<uint8_t>(m); }  // never an ACK body
constexpr Layout layout_of(Message m) { return static_cast<Layout>((m >> 8) & ~kAckBit); }

// The commands: the one list is_command and decode_command look a type up in.
constexpr Message kCommands[] GL_PROTO_FLASH = {
    message(kHelloRequest, 0, kNoBody),
    message(kPing, 0, kPingBody),
    message(kSetGait, 0, kGaitBody),
    message(kGetGait, 0, kNoBody),
    message(kSetServoCal, 0, kServoCalBody),
    message(kGetServoCal, 0, kServoIndexBody),
    message(kSetGeometry, 0, kGeometryBody),
    message(kGetGeometry, 0, kNoBody),
    message(kSaveCalibration, 0, kNoBody),
    message(kSetLinkConfig, 0, kLinkConfigBody),
    message(kHoldPose, 0, kHoldPoseBody),
    message(kStartTrial, 0, kStartTrialBody),
    message(kStop, 0, kNoBody),
    message(kGetStatus, 0, kNoBody),
    message(kGetTrialResult, 0, kNoBody),
    message(kClearFault, 0, kNoBody),
    message(kSetSteering, 0, kSteeringBody),
    message(kLimp, 0, kNoBody),
};
static_assert(sizeof kCommands / sizeof kCommands[0] == kCommandCount, "a record per command type");
constexpr bool in_catalogue_order(uint8_t i = 0) {
    return i == kCommandCount ||
           (type_of(kCommands[i]) == kCommandTypes[i] && in_catalogue_order(static_cast<uint8_t>(i + 1)));
}
static_assert(in_catalogue_order(), "kCommands lists the commands in kCommandTypes' order");
constexpr bool no_ack_body(uint8_t i = 0) {
    return i == kCommandCount || (!is_ack(kCommands[i]) && command_type_of(kCommands[i]) == type_of(kCommands[i]) &&
                                  no_ack_body(static_cast<uint8_t>(i + 1)));
}
static_assert(no_ack_body(), "a command's record is never an ACK body's (command_type_of)");
// A command's record, at compile time (for the typed encode/decode overloads below).
constexpr Message command(uint8_t type, uint8_t i = 0) {
    return type_of(kCommands[i]) == type ? kCommands[i] : command(type, static_cast<uint8_t>(i + 1));
}
constexpr Message kPingMsg = command(kPing);
constexpr Message kSetGaitMsg = command(kSetGait);
constexpr Message kSetServoCalMsg = command(kSetServoCal);
constexpr Message kGetServoCalMsg = command(kGetServoCal);
constexpr Message kSetGeometryMsg = command(kSetGeometry);
constexpr Message kSetLinkConfigMsg = command(kSetLinkConfig);
constexpr Message kHoldPoseMsg = command(kHoldPose);
constexpr Message kStartTrialMsg = command(kStartTrial);
constexpr Message kSetSteeringMsg = command(kSetSteering);

// Device messages.
constexpr Message kHelloMsg = message(kHello, 0, kHelloBody);
constexpr Message kTelemetryMsg = message(kTelemetry, 0, kTelemetryBody);
constexpr Message kTrialDoneMsg = message(kTrialDone, 0, kTrialDoneBody);
constexpr Message kEventMsg = message(kEvent, 0, kEventBody);
constexpr Message kNackMsg = message(kNack, 0, kNackBody);
// Typed ACK bodies.
constexpr Message kHelloAck = message(kAck, kHelloRequest, kHelloBody);
constexpr Message kPingAck = message(kAck, kPing, kPingAckBody);
constexpr Message kGetGaitAck = message(kAck, kGetGait, kGaitBody);
constexpr Message kGetServoCalAck = message(kAck, kGetServoCal, kServoCalBody);
constexpr Message kGetGeometryAck = message(kAck, kGetGeometry, kGeometryBody);
constexpr Message kGetStatusAck = message(kAck, kGetStatus, kStatusBody);
constexpr Message kGetTrialResultAck = message(kAck, kGetTrialResult, kTrialDoneBody);

}  // namespace

// Every message with a body is encoded here (the typed overloads below pass their record): the
// body starts at payload[at], 0, or 1 after an ACK's acked type.
bool encode(Outgoing o, Frame& f, uint8_t seq) {
    const Message m = o.record;
    const uint8_t at = is_ack(m) ? 1 : 0;
    f.type = type_of(m);
    f.seq = seq;
    if (at != 0) f.payload[0] = acked_of(m);
    const uint8_t r = put_body(f.payload + at, o.body, layout_of(m));
    f.len = static_cast<uint8_t>(at + (r & ~kBodyFailed));
    return !(r & kBodyFailed);
}

namespace {
bool encode_message(const void* x, Frame& f, uint8_t seq, Message m) { return encode(Outgoing{x, m}, f, seq); }

// The body length must be exactly the fixed fields' (plus at most the echo's maximum), checked
// before any field is read, so a read cannot fail halfway and x is left untouched on failure.
bool decode_message(const Frame& f, void* x, Message m) {
    const uint8_t at = is_ack(m) ? 1 : 0;
    if (f.type != type_of(m) || f.len < at || (at != 0 && f.payload[0] != acked_of(m))) return false;
    const uint8_t len = static_cast<uint8_t>(f.len - at);
    const Layout t = layout_of(m);
    if (len < min_body(t) || len > max_body(t)) return false;
    get_body(f.payload + at, len, x, t);
    return true;
}

}  // namespace

// ---- Field (de)serialisation ------------------------------------------------------------------

void write(Writer& w, const GaitWire& x) { write_fields(w, &x, kGaitBody); }
void write(Writer& w, const ServoCalWire& x) { write_fields(w, &x, kServoCalBody); }
void write(Writer& w, const ServoIndexWire& x) { write_fields(w, &x, kServoIndexBody); }
void write(Writer& w, const GeometryWire& x) { write_fields(w, &x, kGeometryBody); }
void write(Writer& w, const LinkConfigWire& x) { write_fields(w, &x, kLinkConfigBody); }
void write(Writer& w, const HoldPoseWire& x) { write_fields(w, &x, kHoldPoseBody); }
void write(Writer& w, const StartTrialWire& x) { write_fields(w, &x, kStartTrialBody); }
void write(Writer& w, const SteeringWire& x) { write_fields(w, &x, kSteeringBody); }
void write(Writer& w, const StatusWire& x) { write_fields(w, &x, kStatusBody); }
void write(Writer& w, const PingWire& x) { write_fields(w, &x, kPingBody); }
void write(Writer& w, const PingAckWire& x) { write_fields(w, &x, kPingAckBody); }
void write(Writer& w, const HelloBody& x) { write_fields(w, &x, kHelloBody); }
void write(Writer& w, const TelemetryWire& x) { write_fields(w, &x, kTelemetryBody); }
void write(Writer& w, const TrialDoneWire& x) { write_fields(w, &x, kTrialDoneBody); }
void write(Writer& w, const EventWire& x) { write_fields(w, &x, kEventBody); }
void write(Writer& w, const NackWire& x) { write_fields(w, &x, kNackBody); }

bool read(Reader& r, GaitWire& x) { return read_fields(r, &x, kGaitBody); }
bool read(Reader& r, ServoCalWire& x) { return read_fields(r, &x, kServoCalBody); }
bool read(Reader& r, ServoIndexWire& x) { return read_fields(r, &x, kServoIndexBody); }
bool read(Reader& r, GeometryWire& x) { return read_fields(r, &x, kGeometryBody); }
bool read(Reader& r, LinkConfigWire& x) { return read_fields(r, &x, kLinkConfigBody); }
bool read(Reader& r, HoldPoseWire& x) { return read_fields(r, &x, kHoldPoseBody); }
bool read(Reader& r, StartTrialWire& x) { return read_fields(r, &x, kStartTrialBody); }
bool read(Reader& r, SteeringWire& x) { return read_fields(r, &x, kSteeringBody); }
bool read(Reader& r, StatusWire& x) { return read_fields(r, &x, kStatusBody); }
bool read(Reader& r, PingWire& x) { return read_fields(r, &x, kPingBody); }
bool read(Reader& r, PingAckWire& x) { return read_fields(r, &x, kPingAckBody); }
bool read(Reader& r, HelloBody& x) { return read_fields(r, &x, kHelloBody); }
bool read(Reader& r, TelemetryWire& x) { return read_fields(r, &x, kTelemetryBody); }
bool read(Reader& r, TrialDoneWire& x) { return read_fields(r, &x, kTrialDoneBody); }
bool read(Reader& r, EventWire& x) { return read_fields(r, &x, kEventBody); }
bool read(Reader& r, NackWire& x) { return read_fields(r, &x, kNackBody); }

void to_wire(const GeometryWire& x, uint8_t* out) { put_body(out, &x, kGeometryBody); }
void to_wire(const ServoCalWire& x, uint8_t* out) { put_body(out, &x, kServoCalBody); }
void from_wire(const uint8_t* in, GeometryWire& x) { get_body(in, kGeometryWireSize, &x, kGeometryBody); }
void from_wire(const uint8_t* in, ServoCalWire& x) { get_body(in, kServoCalWireSize, &x, kServoCalBody); }

// ---- Whole messages -------------------------------------------------------------------------

namespace {
// The record of a command type at run time; null for anything else.
const Message* find_command(uint8_t type) {
    for (const Message* m = kCommands; m != kCommands + kCommandCount; ++m)
        if (type_of(load(m)) == type) return m;
    return nullptr;
}
}  // namespace

bool is_command(uint8_t type) { return find_command(type) != nullptr; }

bool decode_command(const Frame& f, CommandBody& body) {
    return decode_command_status(f, body) == CommandDecode::decoded;
}

CommandDecode decode_command_status(const Frame& f, CommandBody& body) {
    const uint8_t i = decode_command_index(f, body);
    return i == kNotCommand  ? CommandDecode::not_command
           : i == kBadLength ? CommandDecode::bad_length
                             : CommandDecode::decoded;
}

// decode_message's steps for a command's record (never an ACK body: the body starts the payload),
// in the look-up loop itself.
uint8_t decode_command_index(const Frame& f, CommandBody& body) {
    for (uint8_t i = 0; i != kCommandCount; ++i) {
        const Message m = load(&kCommands[i]);
        if (command_type_of(m) != f.type) continue;
        const Layout t = layout_of(m);
        // min_body(t) <= f.len <= max_body(t) in one unsigned compare (a shorter body wraps).
        const uint8_t lo = min_body(t);
        if (static_cast<uint8_t>(f.len - lo) > static_cast<uint8_t>(max_body(t) - lo)) return kBadLength;
        get_body(f.payload, f.len, &body, t);
        return i;
    }
    return kNotCommand;
}

bool encode_empty(uint8_t type, Frame& f, uint8_t seq) {
    f.type = type;
    f.seq = seq;
    f.len = 0;
    return true;
}
bool decode_empty(const Frame& f, uint8_t type) { return f.type == type && f.len == 0; }

bool encode(const HelloRequest&, Frame& f, uint8_t seq) { return encode_empty(kHelloRequest, f, seq); }
bool encode(const PingWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kPingMsg); }
bool encode(const GaitWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kSetGaitMsg); }
bool encode(const GetGait&, Frame& f, uint8_t seq) { return encode_empty(kGetGait, f, seq); }
bool encode(const ServoCalWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kSetServoCalMsg); }
bool encode(const ServoIndexWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetServoCalMsg); }
bool encode(const GeometryWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kSetGeometryMsg); }
bool encode(const GetGeometry&, Frame& f, uint8_t seq) { return encode_empty(kGetGeometry, f, seq); }
bool encode(const SaveCalibration&, Frame& f, uint8_t seq) { return encode_empty(kSaveCalibration, f, seq); }
bool encode(const LinkConfigWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kSetLinkConfigMsg); }
bool encode(const HoldPoseWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kHoldPoseMsg); }
bool encode(const StartTrialWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kStartTrialMsg); }
bool encode(const Stop&, Frame& f, uint8_t seq) { return encode_empty(kStop, f, seq); }
bool encode(const GetStatus&, Frame& f, uint8_t seq) { return encode_empty(kGetStatus, f, seq); }
bool encode(const GetTrialResult&, Frame& f, uint8_t seq) { return encode_empty(kGetTrialResult, f, seq); }
bool encode(const ClearFault&, Frame& f, uint8_t seq) { return encode_empty(kClearFault, f, seq); }
bool encode(const SteeringWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kSetSteeringMsg); }
bool encode(const Limp&, Frame& f, uint8_t seq) { return encode_empty(kLimp, f, seq); }
bool encode(const HelloBody& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kHelloMsg); }
bool encode(const TelemetryWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kTelemetryMsg); }
bool encode(const TrialDoneWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kTrialDoneMsg); }
bool encode(const EventWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kEventMsg); }
bool encode(const NackWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kNackMsg); }

bool decode(const Frame& f, HelloRequest&) { return decode_empty(f, kHelloRequest); }
bool decode(const Frame& f, PingWire& x) { return decode_message(f, &x, kPingMsg); }
bool decode(const Frame& f, GaitWire& x) { return decode_message(f, &x, kSetGaitMsg); }
bool decode(const Frame& f, GetGait&) { return decode_empty(f, kGetGait); }
bool decode(const Frame& f, ServoCalWire& x) { return decode_message(f, &x, kSetServoCalMsg); }
bool decode(const Frame& f, ServoIndexWire& x) { return decode_message(f, &x, kGetServoCalMsg); }
bool decode(const Frame& f, GeometryWire& x) { return decode_message(f, &x, kSetGeometryMsg); }
bool decode(const Frame& f, GetGeometry&) { return decode_empty(f, kGetGeometry); }
bool decode(const Frame& f, SaveCalibration&) { return decode_empty(f, kSaveCalibration); }
bool decode(const Frame& f, LinkConfigWire& x) { return decode_message(f, &x, kSetLinkConfigMsg); }
bool decode(const Frame& f, HoldPoseWire& x) { return decode_message(f, &x, kHoldPoseMsg); }
bool decode(const Frame& f, StartTrialWire& x) { return decode_message(f, &x, kStartTrialMsg); }
bool decode(const Frame& f, Stop&) { return decode_empty(f, kStop); }
bool decode(const Frame& f, GetStatus&) { return decode_empty(f, kGetStatus); }
bool decode(const Frame& f, GetTrialResult&) { return decode_empty(f, kGetTrialResult); }
bool decode(const Frame& f, ClearFault&) { return decode_empty(f, kClearFault); }
bool decode(const Frame& f, SteeringWire& x) { return decode_message(f, &x, kSetSteeringMsg); }
bool decode(const Frame& f, Limp&) { return decode_empty(f, kLimp); }
bool decode(const Frame& f, HelloBody& x) { return decode_message(f, &x, kHelloMsg); }
bool decode(const Frame& f, TelemetryWire& x) { return decode_message(f, &x, kTelemetryMsg); }
bool decode(const Frame& f, TrialDoneWire& x) { return decode_message(f, &x, kTrialDoneMsg); }
bool decode(const Frame& f, EventWire& x) { return decode_message(f, &x, kEventMsg); }
bool decode(const Frame& f, NackWire& x) { return decode_message(f, &x, kNackMsg); }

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

bool encode_ack(const HelloBody& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kHelloAck); }
bool encode_ack(const PingAckWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kPingAck); }
bool encode_ack(const GaitWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetGaitAck); }
bool encode_ack(const ServoCalWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetServoCalAck); }
bool encode_ack(const GeometryWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetGeometryAck); }
bool encode_ack(const StatusWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetStatusAck); }
bool encode_ack(const TrialDoneWire& x, Frame& f, uint8_t seq) {
    return encode_message(&x, f, seq, kGetTrialResultAck);
}
Outgoing outgoing(const HelloBody& x) { return {&x, kHelloMsg}; }
Outgoing outgoing(const TelemetryWire& x) { return {&x, kTelemetryMsg}; }
Outgoing outgoing(const TrialDoneWire& x) { return {&x, kTrialDoneMsg}; }
Outgoing outgoing(const EventWire& x) { return {&x, kEventMsg}; }
Outgoing outgoing_ack(const HelloBody& x) { return {&x, kHelloAck}; }
Outgoing outgoing_ack(const PingAckWire& x) { return {&x, kPingAck}; }
Outgoing outgoing_ack(const GaitWire& x) { return {&x, kGetGaitAck}; }
Outgoing outgoing_ack(const ServoCalWire& x) { return {&x, kGetServoCalAck}; }
Outgoing outgoing_ack(const GeometryWire& x) { return {&x, kGetGeometryAck}; }
Outgoing outgoing_ack(const StatusWire& x) { return {&x, kGetStatusAck}; }
Outgoing outgoing_ack(const TrialDoneWire& x) { return {&x, kGetTrialResultAck}; }
bool decode_ack(const Frame& f, HelloBody& x) { return decode_message(f, &x, kHelloAck); }
bool decode_ack(const Frame& f, PingAckWire& x) { return decode_message(f, &x, kPingAck); }
bool decode_ack(const Frame& f, GaitWire& x) { return decode_message(f, &x, kGetGaitAck); }
bool decode_ack(const Frame& f, ServoCalWire& x) { return decode_message(f, &x, kGetServoCalAck); }
bool decode_ack(const Frame& f, GeometryWire& x) { return decode_message(f, &x, kGetGeometryAck); }
bool decode_ack(const Frame& f, StatusWire& x) { return decode_message(f, &x, kGetStatusAck); }
bool decode_ack(const Frame& f, TrialDoneWire& x) { return decode_message(f, &x, kGetTrialResultAck); }

}  // namespace proto
}  // namespace gl
