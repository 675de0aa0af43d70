// The setup a session ran with (issue 14 item 8), journaled as the detail of each
// session_start event: --robot and --camera, the robot, arena and intrinsics files (absolute
// path, size, CRC-32 of the content), the sim options, and the board's identity (HELLO robot id,
// boot counter, firmware version, reset cause; USB serial, VID:PID, port). `gaitlab train
// --resume DIR` restores every option the command line does not give from the last one and
// reports each file whose content changed since, and a different board.
#pragma once
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "rig/rig.h"
#include "trainer/journal.h"
#include "trainer/rig_probe.h"

namespace gl::rig {

// {"path": absolute, "size": bytes, "crc32": "8 hex digits"} or {"path": ..., "missing": true};
// null for an empty path.
nlohmann::json file_stamp(const std::string& path);

nlohmann::json setup_json(const RigSpec& spec, const trainer::BoardIdentity& board);

// The setup of the journal's last session_start event (nullopt: none, an older journal).
std::optional<nlohmann::json> last_setup(const trainer::Journal& journal);

// `given` with every option not in `given_options` (their long names without dashes: robot,
// camera, robot-file, arena, intrinsics, eeprom, payload-g, realtime) taken from `setup`.
RigSpec restore_spec(const nlohmann::json& setup, const RigSpec& given, const std::set<std::string>& given_options);

// What differs between the journaled setup and the one in use now, one line each for people:
// a file whose content changed (or that is gone), another board.
std::vector<std::string> setup_changes(const nlohmann::json& then, const nlohmann::json& now);

}  // namespace gl::rig
