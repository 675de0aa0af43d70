// Human-readable names of the protocol's numbers, for logs and error messages.
#include "protocol/messages.h"

namespace gl {
namespace proto {

const char* type_name(uint8_t type) {
    switch (type) {
    case kHelloRequest: return "HELLO_REQUEST";
    case kPing: return "PING";
    case kSetGait: return "SET_GAIT";
    case kGetGait: return "GET_GAIT";
    case kSetServoCal: return "SET_SERVO_CAL";
    case kGetServoCal: return "GET_SERVO_CAL";
    case kSetGeometry: return "SET_GEOMETRY";
    case kGetGeometry: return "GET_GEOMETRY";
    case kSaveCalibration: return "SAVE_CALIBRATION";
    case kSetLinkConfig: return "SET_LINK_CONFIG";
    case kHoldPose: return "HOLD_POSE";
    case kStartTrial: return "START_TRIAL";
    case kStop: return "STOP";
    case kGetStatus: return "GET_STATUS";
    case kGetTrialResult: return "GET_TRIAL_RESULT";
    case kClearFault: return "CLEAR_FAULT";
    case kSetSteering: return "SET_STEERING";
    case kLimp: return "LIMP";
    case kHello: return "HELLO";
    case kTelemetry: return "TELEMETRY";
    case kTrialDone: return "TRIAL_DONE";
    case kEvent: return "EVENT";
    case kAck: return "ACK";
    case kNack: return "NACK";
    default: return "?";
    }
}

const char* nack_name(uint8_t code) {
    switch (static_cast<NackCode>(code)) {
    case NackCode::unknown_type: return "unknown_type";
    case NackCode::bad_length: return "bad_length";
    case NackCode::bad_parameter: return "bad_parameter";
    case NackCode::wrong_state: return "wrong_state";
    case NackCode::unreachable: return "unreachable";
    case NackCode::storage_failed: return "storage_failed";
    case NackCode::no_result: return "no_result";
    case NackCode::fault_active: return "fault_active";
    }
    return "?";
}

const char* event_name(uint8_t code) {
    switch (static_cast<EventCode>(code)) {
    case EventCode::watchdog_reset: return "watchdog_reset";
    case EventCode::over_current: return "over_current";
    case EventCode::low_battery: return "low_battery";
    case EventCode::bad_parameter: return "bad_parameter";
    case EventCode::sensor_missing: return "sensor_missing";
    case EventCode::failsafe: return "failsafe";
    case EventCode::storage_defaults: return "storage_defaults";
    case EventCode::unreachable_target: return "unreachable_target";
    case EventCode::link_errors: return "link_errors";
    case EventCode::boot: return "boot";
    case EventCode::rx_overrun: return "rx_overrun";
    }
    return "?";
}

const char* end_reason_name(uint8_t reason) {
    switch (static_cast<EndReason>(reason)) {
    case EndReason::completed: return "completed";
    case EndReason::stopped_by_host: return "stopped_by_host";
    case EndReason::failsafe: return "failsafe";
    case EndReason::over_current: return "over_current";
    case EndReason::low_battery: return "low_battery";
    case EndReason::sensor_missing: return "sensor_missing";
    case EndReason::unreachable: return "unreachable";
    case EndReason::fault: return "fault";
    case EndReason::released: return "released";
    }
    return "?";
}

const char* state_name(uint8_t state) {
    switch (static_cast<DeviceState>(state)) {
    case DeviceState::idle: return "idle";
    case DeviceState::holding_pose: return "holding_pose";
    case DeviceState::running_trial: return "running_trial";
    case DeviceState::fault: return "fault";
    }
    return "?";
}

const char* reset_cause_name(uint8_t cause) {
    switch (static_cast<ResetCause>(cause)) {
    case ResetCause::unknown: return "unknown";
    case ResetCause::power_on: return "power_on";
    case ResetCause::external: return "external";
    case ResetCause::brown_out: return "brown_out";
    case ResetCause::watchdog: return "watchdog";
    case ResetCause::software: return "software";
    }
    return "?";
}

const char* param_name(uint8_t index) {
    static const char* const kNames[] = {"T",    "phi1", "psi1", "phi2", "psi2", "phi3", "psi3",
                                         "phi4", "psi4", "phib", "psib", "L",    "path"};
    if (index < sizeof kNames / sizeof kNames[0]) return kNames[index];
    if (index == kParamNone) return "none";
    return "?";
}

}  // namespace proto
}  // namespace gl
