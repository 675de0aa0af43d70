// One valid frame of every message type, with distinctive values (negative numbers, zeros,
// 0xFF bytes, full-range fields) so round trips and corruption tests exercise real content.
// Shared by the protocol tests and the fuzz corpus generator.
#pragma once
#include <stdint.h>
#include <string.h>

#include <vector>

#include "protocol/paper_gaits.h"
#include "protocol/messages.h"

namespace gl::proto::samples {

inline ServoCalWire servo_cal() { return ServoCalWire{5, 1500, -1, 6366, -4500, 600, 2400}; }

inline GeometryWire geometry() { return GeometryWire{7, 3500, 4200, 6800, 500, 8000, 1500, -250, 1500, 600}; }

inline LinkConfigWire link_config() { return LinkConfigWire{500, 20}; }

inline HoldPoseWire hold_pose() {
    HoldPoseWire h{};
    h.mode = kHoldFootTargets;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        hold_foot_x(h, leg) = static_cast<int16_t>(-1750 + 1000 * leg);
        hold_foot_y(h, leg) = -8000;
    }
    hold_back(h) = -1234;
    return h;
}

inline StartTrialWire start_trial() { return StartTrialWire{7, -1}; }

inline SteeringWire steering() { return SteeringWire{100, -40}; }

inline StatusWire status() { return StatusWire{2, 0, 123456789u, 65535, 3}; }

inline PingWire ping() {
    PingWire p{};
    p.len = 5;
    const uint8_t e[5] = {0x00, 0xFF, 0x00, 0x7F, 0x80};
    memcpy(p.echo, e, 5);
    return p;
}

inline PingAckWire ping_ack() {
    PingAckWire p{};
    p.uptime_ms = 0xDEADBEEFu;
    p.len = 3;
    p.echo[0] = 1;
    p.echo[1] = 0;
    p.echo[2] = 2;
    return p;
}

// A protocol 1.0 device's HELLO (fixed, so the recorded bytes stay valid as the minor grows).
inline HelloBody hello() {
    return HelloBody{
        1,          0, 0x0102, 7, 42, 4, kHelloFlagCurrentSensorOk, kCapTelemetry | kCapCurrentSensor | kCapStorage,
        kMaxPayload};
}

inline TelemetryWire telemetry() {
    TelemetryWire t{};
    t.t_ms = 3600000u;
    t.state = 2;
    t.current_dma = -12345;
    t.bus_mv = 5021;
    t.charge_uas = -2000000000;
    t.energy_uj = 2000000000;
    t.cycles_done = 6;
    for (uint8_t i = 0; i < kServoChannels; ++i) t.servo_us[i] = static_cast<uint16_t>(1000 + 111 * i);
    return t;
}

inline TrialDoneWire trial_done() { return TrialDoneWire{5530, 1800000, 9000000, 7, 1, 553}; }

inline EventWire event() { return EventWire{4, 11, 6001}; }

inline NackWire nack() { return NackWire{kSetGait, 3, 4}; }

// Every message type once, encoded with distinct seq numbers.
inline std::vector<Frame> all_frames() {
    std::vector<Frame> v;
    uint8_t seq = 1;
    auto add = [&](const auto& x) {
        Frame f{};
        encode(x, f, seq++);
        v.push_back(f);
    };
    add(HelloRequest{});
    add(ping());
    add(paper_active_gait_wire());
    add(GetGait{});
    add(servo_cal());
    add(ServoIndexWire{8});
    add(geometry());
    add(GetGeometry{});
    add(SaveCalibration{});
    add(link_config());
    add(hold_pose());
    add(start_trial());
    add(Stop{});
    add(GetStatus{});
    add(GetTrialResult{});
    add(ClearFault{});
    add(hello());
    add(telemetry());
    add(trial_done());
    add(event());
    add(nack());
    auto add_ack = [&](const auto& x) {
        Frame f{};
        encode_ack(x, f, seq++);
        v.push_back(f);
    };
    add_ack(hello());
    add_ack(ping_ack());
    add_ack(paper_active_gait_wire());
    add_ack(servo_cal());
    add_ack(geometry());
    add_ack(status());
    add_ack(trial_done());
    Frame f{};
    encode_ack(kSetGait, nullptr, 0, f, seq++);
    v.push_back(f);
    // The commands of 1.2, after the 1.0 set (whose recorded seqs stay as they were).
    add(steering());
    add(Limp{});
    return v;
}

}  // namespace gl::proto::samples
