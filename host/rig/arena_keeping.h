// The arena keeper (trainer/arena_keeper.h) for a rig and a session: the session's boundary
// margin and trial length, the rig's arena and Assistance, the robot file's homing gait and
// budget. keep_in_arena = false when the sim's experimenter keeps the robot in (then the
// keeper only counts and journals the interventions).
#pragma once
#include <memory>
#include "config/session_config.h"
#include "rig/rig.h"
#include "trainer/arena_keeper.h"

namespace gl::rig {

std::unique_ptr<trainer::ArenaKeeper> make_arena_keeper(Rig& rig, const config::SessionConfig& session,
                                                        trainer::Journal& journal, trainer::ProgressReporter* progress,
                                                        bool keep_in_arena);

}  // namespace gl::rig
