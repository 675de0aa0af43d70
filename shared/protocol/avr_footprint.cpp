// The device side of the protocol alone on the ATmega328P, to measure its footprint
// (docs/protocol.md, section 8): the calls the firmware makes, and a loop around them. Bytes come
// from and go to the USART's data register, so the compiler can fold nothing: every command is
// decoded (or refused with a NACK) and answered with its typed ACK, every device message is
// encoded, the calibration records go to and from their EEPROM bytes. avr_footprint_baseline.cpp
// is the same I/O loop without the protocol: the difference between the two images is the
// protocol's.
#include <avr/io.h>

#include "protocol/frame.h"
#include "protocol/messages.h"

namespace {

using namespace gl::proto;

FrameDecoder rx;
CommandBody body;
uint8_t wire[kMaxEncodedFrame];
uint8_t eeprom[kGeometryWireSize + kServoCalWireSize];
// The records a device keeps and reports.
HelloBody hello;
PingAckWire ping_ack;
GaitWire gait;
ServoCalWire servo_cal;
GeometryWire geometry;
StatusWire status;
TrialDoneWire trial_done;
TelemetryWire telemetry;
EventWire event;

void put(uint8_t b) {
    while (!(UCSR0A & _BV(UDRE0))) {
    }
    UDR0 = b;
}

void send(const Frame& f) {
    const size_t n = encode_frame(f, wire, sizeof wire);
    for (size_t i = 0; i < n; ++i) put(wire[i]);
}

// The answer to the command at index i of kCommandTypes, built in f (the command's own frame).
void answer(uint8_t i, Frame& f) {
    switch (i) {
    case command_index(kHelloRequest): encode(outgoing_ack(hello), f, f.seq); return;
    case command_index(kPing):
        ping_ack.len = body.ping.len;
        for (uint8_t k = 0; k < body.ping.len; ++k) ping_ack.echo[k] = body.ping.echo[k];
        encode(outgoing_ack(ping_ack), f, f.seq);
        return;
    case command_index(kSetGait): gait = body.gait; break;
    case command_index(kGetGait): encode(outgoing_ack(gait), f, f.seq); return;
    case command_index(kSetServoCal):
        servo_cal = body.servo_cal;
        to_wire(servo_cal, eeprom + kGeometryWireSize);
        break;
    case command_index(kGetServoCal): encode(outgoing_ack(servo_cal), f, f.seq); return;
    case command_index(kSetGeometry):
        geometry = body.geometry;
        to_wire(geometry, eeprom);
        break;
    case command_index(kGetGeometry): encode(outgoing_ack(geometry), f, f.seq); return;
    case command_index(kSaveCalibration):
        from_wire(eeprom, geometry);
        from_wire(eeprom + kGeometryWireSize, servo_cal);
        break;
    case command_index(kSetLinkConfig): event.value = body.link_config.telemetry_period_ms; break;
    case command_index(kHoldPose): event.value = static_cast<uint16_t>(body.hold_pose.value[8]); break;
    case command_index(kStartTrial): trial_done.cycles_done = body.start_trial.cycles; break;
    case command_index(kSetSteering): event.detail = static_cast<uint8_t>(body.steering.right_pct); break;
    case command_index(kGetStatus): encode(outgoing_ack(status), f, f.seq); return;
    case command_index(kGetTrialResult): encode(outgoing_ack(trial_done), f, f.seq); return;
    default: break;
    }
    encode_ack(f.type, nullptr, 0, f, f.seq);
}

}  // namespace

int main() {
    for (;;) {
        while (!(UCSR0A & _BV(RXC0))) {
        }
        if (rx.push(UDR0) != FrameDecoder::Result::frame) continue;
        Frame& f = rx.frame();
        const uint8_t i = decode_command_index(f, body);
        if (i == kNotCommand) encode_nack(f.type, NackCode::unknown_type, kParamNone, f, f.seq);
        else if (i == kBadLength) encode_nack(f.type, NackCode::bad_length, kParamNone, f, f.seq);
        else answer(i, f);
        send(f);
        // One device message after each reply, by the reply's sequence number.
        Frame m;
        switch (f.seq & 3) {
        case 0: encode(outgoing(hello), m, f.seq); break;
        case 1: encode(outgoing(telemetry), m, f.seq); break;
        case 2: encode(outgoing(trial_done), m, f.seq); break;
        default: encode(outgoing(event), m, f.seq); break;
        }
        send(m);
    }
}
