#include "protocol/messages.h"

#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

namespace gl {
namespace proto {

// ---- Layouts --------------------------------------------------------------------------------
//
// Each wire struct is described once, by a table of its fields in wire order, and one routine
// pair (write_fields / read_fields) walks any table. Field-by-field functions per message cost
// 80..120 bytes of AVR code each; a table costs 2 bytes per field and lives in flash.
//
// A field is copied byte for byte: the wire is little-endian and so are both targets (AVR, x86 /
// ARM hosts), so the width only sets the unit in which a short buffer stops a write or a read,
// the same unit as the Writer/Reader calls of the hand-written code. Signedness does not matter
// for a two's complement copy.

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "fields are copied byte for byte onto a little-endian wire");

namespace {

// One table entry: the field's byte offset in the struct (low byte) and its shape count << 3 |
// width (high byte): count elements of width 1, 2 or 4 bytes, so an array is one entry. Width 0
// is the echo of PING and its ACK: a length byte at the offset, then up to count bytes.
using Field = uint16_t;
constexpr Field kEnd = 0;  // ends every table (count 0)

constexpr Field field(size_t offset, unsigned width, unsigned count) {
    return static_cast<Field>(offset | (count << 3 | width) << 8);
}
constexpr unsigned width_of(Field e) { return (e >> 8) & 7u; }
constexpr unsigned count_of(Field e) { return e >> 11; }

// Width and count of a member's type: a scalar, or an array of scalars.
template <class U>
struct Shape {
    static_assert(sizeof(U) == 1 || sizeof(U) == 2 || sizeof(U) == 4, "fields are 1, 2 or 4 bytes");
    static constexpr unsigned width = sizeof(U);
    static constexpr unsigned count = 1;
};
template <class U, size_t N>
struct Shape<U[N]> {
    static_assert(N < 32, "an array entry holds at most 31 elements");
    static constexpr unsigned width = Shape<U>::width;
    static constexpr unsigned count = N;
};

#define GL_FIELD(T, m) \
    field(offsetof(T, m), Shape<decltype(T::m)>::width, Shape<decltype(T::m)>::count)
// The echo: T::len then T::echo right after it (checked below for both structs).
#define GL_ECHO(T) field(offsetof(T, len), 0, sizeof(T::echo))

#if defined(__AVR__)
// In flash, or every table would be copied into the 2 KB of RAM at start-up (as in
// firmware/core/avr_port.h, which the protocol library does not depend on). The AVR reads only
// the catalogue at run time; the layout tables, only at compile time (see Layout below).
#define GL_PROTO_FLASH PROGMEM
#else
#define GL_PROTO_FLASH
Field entry(const Field* p) { return *p; }
#endif

// Compile-time checks of a table: entries in struct order without overlap, an echo only last,
// and the number of fixed wire bytes (the echo excluded), to compare with the documented size.
constexpr bool in_struct_order(const Field* t) {
    unsigned end = 0;
    for (; *t != kEnd; ++t) {
        if ((*t & 0xFF) < end) return false;
        if (width_of(*t) == 0) return t[1] == kEnd;
        end = (*t & 0xFF) + width_of(*t) * count_of(*t);
    }
    return true;
}
constexpr unsigned fixed_size(const Field* t) {
    unsigned n = 0;
    for (; *t != kEnd; ++t) n += width_of(*t) * count_of(*t);
    return n;
}

// The one place per message layout. Field order = wire order = the struct's order (messages.h).
constexpr Field kGaitLayout[] GL_PROTO_FLASH = {
    GL_FIELD(GaitWire, period_ms), GL_FIELD(GaitWire, phase), GL_FIELD(GaitWire, duty),
    GL_FIELD(GaitWire, stride_cmm), kEnd};
constexpr Field kServoCalLayout[] GL_PROTO_FLASH = {
    GL_FIELD(ServoCalWire, index), GL_FIELD(ServoCalWire, centre_us),
    GL_FIELD(ServoCalWire, direction), GL_FIELD(ServoCalWire, scale_dus_per_rad),
    GL_FIELD(ServoCalWire, zero_cdeg), GL_FIELD(ServoCalWire, min_us),
    GL_FIELD(ServoCalWire, max_us), kEnd};
constexpr Field kServoIndexLayout[] GL_PROTO_FLASH = {GL_FIELD(ServoIndexWire, index), kEnd};
constexpr Field kNoLayout[] GL_PROTO_FLASH = {kEnd};   // the commands without a body
constexpr Field kGeometryLayout[] GL_PROTO_FLASH = {
    GL_FIELD(GeometryWire, robot_id), GL_FIELD(GeometryWire, axis_separation_cmm),
    GL_FIELD(GeometryWire, crank_cmm), GL_FIELD(GeometryWire, distal_cmm),
    GL_FIELD(GeometryWire, singularity_margin_cdeg), GL_FIELD(GeometryWire, stance_height_cmm),
    GL_FIELD(GeometryWire, swing_height_cmm), GL_FIELD(GeometryWire, x_offset_cmm),
    GL_FIELD(GeometryWire, back_amplitude_cdeg), GL_FIELD(GeometryWire, max_slew_deg_s), kEnd};
constexpr Field kLinkConfigLayout[] GL_PROTO_FLASH = {
    GL_FIELD(LinkConfigWire, failsafe_timeout_ms), GL_FIELD(LinkConfigWire, telemetry_period_ms),
    kEnd};
constexpr Field kHoldPoseLayout[] GL_PROTO_FLASH = {
    GL_FIELD(HoldPoseWire, mode), GL_FIELD(HoldPoseWire, value), kEnd};
constexpr Field kStartTrialLayout[] GL_PROTO_FLASH = {
    GL_FIELD(StartTrialWire, cycles), GL_FIELD(StartTrialWire, direction), kEnd};
constexpr Field kStatusLayout[] GL_PROTO_FLASH = {
    GL_FIELD(StatusWire, state), GL_FIELD(StatusWire, fault_event),
    GL_FIELD(StatusWire, uptime_ms), GL_FIELD(StatusWire, rx_frames_ok),
    GL_FIELD(StatusWire, rx_frames_bad), kEnd};
constexpr Field kPingLayout[] GL_PROTO_FLASH = {GL_ECHO(PingWire), kEnd};
constexpr Field kPingAckLayout[] GL_PROTO_FLASH = {
    GL_FIELD(PingAckWire, uptime_ms), GL_ECHO(PingAckWire), kEnd};
constexpr Field kHelloLayout[] GL_PROTO_FLASH = {
    GL_FIELD(HelloBody, proto_major), GL_FIELD(HelloBody, proto_minor),
    GL_FIELD(HelloBody, fw_version), GL_FIELD(HelloBody, robot_id),
    GL_FIELD(HelloBody, boot_counter), GL_FIELD(HelloBody, reset_cause),
    GL_FIELD(HelloBody, flags), GL_FIELD(HelloBody, capabilities),
    GL_FIELD(HelloBody, max_payload), kEnd};
constexpr Field kTelemetryLayout[] GL_PROTO_FLASH = {
    GL_FIELD(TelemetryWire, t_ms), GL_FIELD(TelemetryWire, state),
    GL_FIELD(TelemetryWire, current_dma), GL_FIELD(TelemetryWire, bus_mv),
    GL_FIELD(TelemetryWire, charge_uas), GL_FIELD(TelemetryWire, energy_uj),
    GL_FIELD(TelemetryWire, cycles_done), GL_FIELD(TelemetryWire, servo_us), kEnd};
constexpr Field kTrialDoneLayout[] GL_PROTO_FLASH = {
    GL_FIELD(TrialDoneWire, duration_ms), GL_FIELD(TrialDoneWire, charge_uas),
    GL_FIELD(TrialDoneWire, energy_uj), GL_FIELD(TrialDoneWire, cycles_done),
    GL_FIELD(TrialDoneWire, end_reason), GL_FIELD(TrialDoneWire, samples), kEnd};
constexpr Field kEventLayout[] GL_PROTO_FLASH = {
    GL_FIELD(EventWire, code), GL_FIELD(EventWire, detail), GL_FIELD(EventWire, value), kEnd};
constexpr Field kNackLayout[] GL_PROTO_FLASH = {
    GL_FIELD(NackWire, acked_type), GL_FIELD(NackWire, code), GL_FIELD(NackWire, param_index),
    kEnd};

#define GL_CHECK_LAYOUT(t, size) \
    static_assert(in_struct_order(t) && fixed_size(t) == (size), #t " does not match " #size)
GL_CHECK_LAYOUT(kGaitLayout, kGaitWireSize);
GL_CHECK_LAYOUT(kServoCalLayout, kServoCalWireSize);
GL_CHECK_LAYOUT(kServoIndexLayout, kServoIndexWireSize);
GL_CHECK_LAYOUT(kGeometryLayout, kGeometryWireSize);
GL_CHECK_LAYOUT(kLinkConfigLayout, kLinkConfigWireSize);
GL_CHECK_LAYOUT(kHoldPoseLayout, kHoldPoseWireSize);
GL_CHECK_LAYOUT(kStartTrialLayout, kStartTrialWireSize);
GL_CHECK_LAYOUT(kStatusLayout, kStatusWireSize);
GL_CHECK_LAYOUT(kPingLayout, 0);
GL_CHECK_LAYOUT(kPingAckLayout, 4);
GL_CHECK_LAYOUT(kHelloLayout, kHelloBodySize);
GL_CHECK_LAYOUT(kTelemetryLayout, kTelemetryWireSize);
GL_CHECK_LAYOUT(kTrialDoneLayout, kTrialDoneWireSize);
GL_CHECK_LAYOUT(kEventLayout, kEventWireSize);
GL_CHECK_LAYOUT(kNackLayout, kNackWireSize);
static_assert(offsetof(PingWire, echo) == offsetof(PingWire, len) + 1 &&
                  offsetof(PingAckWire, echo) == offsetof(PingAckWire, len) + 1 &&
                  sizeof(PingWire::echo) == kPingMaxEcho && sizeof(PingAckWire::echo) == kPingMaxEcho,
              "GL_ECHO: the echo bytes follow their length byte");

// put_body's result: the body's length, with this bit set when it could not be written whole (a
// body is at most kMaxPayload bytes, below it).
constexpr uint8_t kBodyFailed = 0x80;
static_assert(kMaxPayload < kBodyFailed, "a body's length leaves kBodyFailed clear");

#if defined(__AVR__)
// On the AVR a wire struct is its own wire image: no padding (alignment 1), little-endian, the
// fields in wire order (the tables' order, checked above against the struct's offsets; the sizes
// below). So a layout boils down to the number of fixed bytes and whether the echo follows, and
// a body is copied in one piece: the table walk costs ~700 bytes of the 16 KB image.
// One difference from the walk: a body that does not fit a Writer, or is not all there in a
// Reader, is not written or stored at all (the walk stops after the fields that fit). The
// firmware's buffers always hold a whole body.
// The number of fixed bytes (bits 0..6), kEcho when a length byte and up to kPingMaxEcho bytes
// follow them. A scalar: an immediate at every use (a struct of two bytes was kept in RAM).
using Layout = uint8_t;
constexpr Layout kEcho = 0x80;
constexpr bool has_echo(const Field* t) { return *t != kEnd && (width_of(*t) == 0 || has_echo(t + 1)); }
constexpr Layout as_layout(const Field* t) { return static_cast<Layout>(fixed_size(t) | (has_echo(t) ? kEcho : 0)); }
constexpr uint8_t fixed_of(Layout t) { return t & static_cast<uint8_t>(~kEcho); }
#define GL_LAYOUT(T, table)                                                                          \
    as_layout(table);                                                                             \
    static_assert(sizeof(T) == fixed_size(table) + (has_echo(table) ? 1 + kPingMaxEcho : 0), \
                  #T ": the struct is not its wire image");                                   \
    static_assert(fixed_size(table) + (has_echo(table) ? kPingMaxEcho : 0) <= kMaxAckBody,     \
                  #T ": the body fits any frame, an ACK's included")

void write_fields(Writer& w, const void* x, Layout t) {
    const uint8_t* p = static_cast<const uint8_t*>(x);
    w.bytes(p, fixed_of(t));
    if (!(t & kEcho)) return;
    p += fixed_of(t);
    if (*p > kPingMaxEcho) return w.fail();   // longer than the protocol allows
    w.bytes(p + 1, *p);
}

bool read_fields(Reader& r, void* x, Layout t) {
    uint8_t* p = static_cast<uint8_t*>(x);
    if (!r.bytes(p, fixed_of(t))) return false;
    if (!(t & kEcho)) return true;
    const size_t n = r.remaining();
    if (n > kPingMaxEcho) return false;
    p += fixed_of(t);
    *p = static_cast<uint8_t>(n);
    return r.bytes(p + 1, n);
}

uint8_t min_body(Layout t) { return fixed_of(t); }
uint8_t max_body(Layout t) { return static_cast<uint8_t>(fixed_of(t) + (t & kEcho ? kPingMaxEcho : 0)); }

// A frame's body straight from and into the struct (the frame always has room: the
// static_assert in GL_LAYOUT). Same results as the Writer / Reader forms on the host's side.
// One byte loop each, stepping over the echo's length byte in the struct: leaf functions without
// the two memcpy calls, their argument set-up and the registers they make the routine save. A
// body without an echo has exactly n bytes, so the step is never reached.
uint8_t put_body(uint8_t* out, uint8_t /*cap*/, const void* x, Layout t) {
    const uint8_t* p = static_cast<const uint8_t*>(x);
    const uint8_t n = fixed_of(t);
    uint8_t end = n;
    uint8_t failed = 0;
    if (t & kEcho) {
        const uint8_t echo = p[n];
        if (echo <= kPingMaxEcho) end = static_cast<uint8_t>(n + echo);
        else failed = kBodyFailed;   // longer than the protocol allows: the fixed fields only
    }
    for (uint8_t i = 0; i < end; ++i) {
        if (i == n) ++p;
        *out++ = *p++;
    }
    return static_cast<uint8_t>(end | failed);
}
// len within [min_body(t), max_body(t)] (checked by the caller).
void get_body(const uint8_t* in, uint8_t len, void* x, Layout t) {
    uint8_t* p = static_cast<uint8_t*>(x);
    const uint8_t n = fixed_of(t);
    if (t & kEcho) p[n] = static_cast<uint8_t>(len - n);
    for (uint8_t i = 0; i < len; ++i) {
        if (i == n) ++p;
        *p++ = *in++;
    }
}
#else
using Layout = const Field*;
constexpr Layout as_layout(const Field* t) { return t; }
#define GL_LAYOUT(T, table) table

// Writes x's fields as t lists them. A Writer that runs out of room stops at the element that
// does not fit (and stays failed), exactly where the Writer calls of the hand-written code did;
// the echo is one all-or-nothing write, as before.
void write_fields(Writer& w, const void* x, const Field* t) {
    for (;; ++t) {
        const Field e = entry(t);
        const uint8_t* p = static_cast<const uint8_t*>(x) + (e & 0xFF);
        uint8_t width = static_cast<uint8_t>(width_of(e));
        uint8_t count = static_cast<uint8_t>(count_of(e));
        if (count == 0) return;
        if (width == 0) {  // echo: one element of *p bytes after the length byte
            if (*p > count) {  // longer than the protocol allows
                w.fail();
                return;
            }
            width = *p++;
            count = 1;
        }
        for (; count != 0; --count, p += width) w.bytes(p, width);
    }
}

// Reads x's fields as t lists them; the echo takes all remaining bytes (false if more than its
// maximum). Returns false at the first element that is not there: the fields before it are
// stored, the others left as they were (as the hand-written code, whose later calls on a failed
// Reader did nothing). The caller checks at_end().
bool read_fields(Reader& r, void* x, const Field* t) {
    for (;; ++t) {
        const Field e = entry(t);
        uint8_t* p = static_cast<uint8_t*>(x) + (e & 0xFF);
        uint8_t width = static_cast<uint8_t>(width_of(e));
        uint8_t count = static_cast<uint8_t>(count_of(e));
        if (count == 0) return true;
        if (width == 0) {  // echo
            const size_t n = r.remaining();
            if (n > count) return false;
            *p++ = static_cast<uint8_t>(n);
            width = static_cast<uint8_t>(n);
            count = 1;
        }
        for (; count != 0; --count, p += width) {
            if (!r.bytes(p, width)) return false;
        }
    }
}

// The body length range of a layout: the fixed fields, plus at most the echo's maximum.
uint8_t body_len(const Field* t, bool longest) {
    uint8_t n = 0;
    for (;; ++t) {
        const Field e = entry(t);
        if (e == kEnd) return n;
        const uint8_t fixed = static_cast<uint8_t>(width_of(e) * count_of(e));
        n = static_cast<uint8_t>(n + (fixed != 0 || !longest ? fixed : count_of(e)));  // an echo has width 0
    }
}
uint8_t min_body(Layout t) { return body_len(t, false); }
uint8_t max_body(Layout t) { return body_len(t, true); }

uint8_t put_body(uint8_t* out, uint8_t cap, const void* x, Layout t) {
    Writer w(out, cap);
    write_fields(w, x, t);
    return static_cast<uint8_t>(w.size() | (w.ok() ? 0 : kBodyFailed));
}
void get_body(const uint8_t* in, uint8_t len, void* x, Layout t) {
    Reader r(in, len);
    read_fields(r, x, t);   // cannot fail: the length is within the layout's range
}
#endif

// Each wire struct's layout in the form the platform walks.
constexpr Layout kNoBody = as_layout(kNoLayout);
constexpr Layout kGaitBody = GL_LAYOUT(GaitWire, kGaitLayout);
constexpr Layout kServoCalBody = GL_LAYOUT(ServoCalWire, kServoCalLayout);
constexpr Layout kServoIndexBody = GL_LAYOUT(ServoIndexWire, kServoIndexLayout);
constexpr Layout kGeometryBody = GL_LAYOUT(GeometryWire, kGeometryLayout);
constexpr Layout kLinkConfigBody = GL_LAYOUT(LinkConfigWire, kLinkConfigLayout);
constexpr Layout kHoldPoseBody = GL_LAYOUT(HoldPoseWire, kHoldPoseLayout);
constexpr Layout kStartTrialBody = GL_LAYOUT(StartTrialWire, kStartTrialLayout);
constexpr Layout kStatusBody = GL_LAYOUT(StatusWire, kStatusLayout);
constexpr Layout kPingBody = GL_LAYOUT(PingWire, kPingLayout);
constexpr Layout kPingAckBody = GL_LAYOUT(PingAckWire, kPingAckLayout);
constexpr Layout kHelloBody = GL_LAYOUT(HelloBody, kHelloLayout);
constexpr Layout kTelemetryBody = GL_LAYOUT(TelemetryWire, kTelemetryLayout);
constexpr Layout kTrialDoneBody = GL_LAYOUT(TrialDoneWire, kTrialDoneLayout);
constexpr Layout kEventBody = GL_LAYOUT(EventWire, kEventLayout);
constexpr Layout kNackBody = GL_LAYOUT(NackWire, kNackLayout);
#undef GL_LAYOUT

// ---- Catalogue: which frame carries which layout ------------------------------------------------
//
// One record per message that has a body, so that every encode/decode overload is a single jump
// into the two cores below with one argument more (the overloads are the public API): the frame
// type; for an ACK body, type kAck and the acked command; the layout.
#if defined(__AVR__)
// On the AVR a record is one 16-bit immediate at every use (no record in flash to load, none
// kept in RAM): the low byte is the frame type, or the acked command of an ACK body; the high
// byte the layout, with kAckBit set for an ACK body (a layout's fixed size stays below it).
using Message = detail::MessageRecord;
static_assert(sizeof(Message) == 2, "a record is one 16-bit immediate");
constexpr Layout kAckBit = 0x40;
static_assert(kMaxAckBody < kAckBit && (kAckBit & kEcho) == 0, "a layout's fixed size (GL_LAYOUT: <= kMaxAckBody) leaves kAckBit clear");
constexpr Message message(uint8_t type, uint8_t acked, Layout layout) {
    return static_cast<Message>(type == kAck ? acked | (layout | kAckBit) << 8 : type | layout << 8);
}
constexpr bool is_ack(Message m) { return (m >> 8) & kAckBit; }
constexpr uint8_t type_of(Message m) { return is_ack(m) ? kAck : static_cast<uint8_t>(m); }
constexpr uint8_t acked_of(Message m) { return static_cast<uint8_t>(m); }
constexpr uint8_t command_type_of(Message m) { return static_cast<uint8_t>(m); }   // never an ACK body
constexpr Layout layout_of(Message m) { return static_cast<Layout>((m >> 8) & ~kAckBit); }
Message load(const Message* m) { return pgm_read_word(m); }
#else
using Message = detail::MessageRecord;   // the layout: a Layout
constexpr Message message(uint8_t type, uint8_t acked, Layout layout) { return {type, acked, layout}; }
constexpr bool is_ack(Message m) { return m.type == kAck; }
constexpr uint8_t type_of(Message m) { return m.type; }
constexpr uint8_t acked_of(Message m) { return m.acked; }
constexpr uint8_t command_type_of(Message m) { return m.type; }
constexpr Layout layout_of(Message m) { return m.layout; }
Message load(const Message* m) { return *m; }
#endif

// The commands: the one list is_command and decode_command look a type up in.
constexpr Message kCommands[] GL_PROTO_FLASH = {
    message(kHelloRequest, 0, kNoBody),   message(kPing, 0, kPingBody),
    message(kSetGait, 0, kGaitBody),       message(kGetGait, 0, kNoBody),
    message(kSetServoCal, 0, kServoCalBody), message(kGetServoCal, 0, kServoIndexBody),
    message(kSetGeometry, 0, kGeometryBody), message(kGetGeometry, 0, kNoBody),
    message(kSaveCalibration, 0, kNoBody), message(kSetLinkConfig, 0, kLinkConfigBody),
    message(kHoldPose, 0, kHoldPoseBody),  message(kStartTrial, 0, kStartTrialBody),
    message(kStop, 0, kNoBody),            message(kGetStatus, 0, kNoBody),
    message(kGetTrialResult, 0, kNoBody),  message(kClearFault, 0, kNoBody),
};
static_assert(sizeof kCommands / sizeof kCommands[0] == kCommandCount, "a record per command type");
constexpr bool in_catalogue_order(uint8_t i = 0) {
    return i == kCommandCount || (type_of(kCommands[i]) == kCommandTypes[i] && in_catalogue_order(static_cast<uint8_t>(i + 1)));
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
    const uint8_t r = put_body(f.payload + at, static_cast<uint8_t>(kMaxPayload - at), o.body, layout_of(m));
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
bool read(Reader& r, StatusWire& x) { return read_fields(r, &x, kStatusBody); }
bool read(Reader& r, PingWire& x) { return read_fields(r, &x, kPingBody); }
bool read(Reader& r, PingAckWire& x) { return read_fields(r, &x, kPingAckBody); }
bool read(Reader& r, HelloBody& x) { return read_fields(r, &x, kHelloBody); }
bool read(Reader& r, TelemetryWire& x) { return read_fields(r, &x, kTelemetryBody); }
bool read(Reader& r, TrialDoneWire& x) { return read_fields(r, &x, kTrialDoneBody); }
bool read(Reader& r, EventWire& x) { return read_fields(r, &x, kEventBody); }
bool read(Reader& r, NackWire& x) { return read_fields(r, &x, kNackBody); }

void to_wire(const GeometryWire& x, uint8_t* out) {
    put_body(out, kGeometryWireSize, &x, kGeometryBody);
}
void to_wire(const ServoCalWire& x, uint8_t* out) {
    put_body(out, kServoCalWireSize, &x, kServoCalBody);
}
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
    return i == kNotCommand ? CommandDecode::not_command : i == kBadLength ? CommandDecode::bad_length : CommandDecode::decoded;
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
bool encode_ack(const TrialDoneWire& x, Frame& f, uint8_t seq) { return encode_message(&x, f, seq, kGetTrialResultAck); }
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
