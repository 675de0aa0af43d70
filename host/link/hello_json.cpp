#include "link/hello_json.h"

#include <cstdio>

namespace gl::link {

nlohmann::ordered_json hello_to_json(const proto::HelloBody& h) {
    char fw[16];
    std::snprintf(fw, sizeof fw, "%u.%u", h.fw_version >> 8, h.fw_version & 0xFF);
    nlohmann::ordered_json caps = nlohmann::ordered_json::array();
    if (h.capabilities & proto::kCapTelemetry) caps.push_back("telemetry");
    if (h.capabilities & proto::kCapCurrentSensor) caps.push_back("current_sensor");
    if (h.capabilities & proto::kCapStorage) caps.push_back("storage");
    if (h.capabilities & proto::kCapEmulator) caps.push_back("emulator");
    return nlohmann::ordered_json{
        {"protocol_version", std::to_string(h.proto_major) + "." + std::to_string(h.proto_minor)},
        {"firmware_version", fw},
        {"robot_id", h.robot_id},
        {"boot_counter", h.boot_counter},
        {"reset_cause", proto::reset_cause_name(h.reset_cause)},
        {"calibration_defaults", (h.flags & proto::kHelloFlagCalibrationDefaults) != 0},
        {"current_sensor_ok", (h.flags & proto::kHelloFlagCurrentSensorOk) != 0},
        {"capabilities", caps},
        {"max_payload", h.max_payload},
    };
}

}  // namespace gl::link
