// The report's account of how the robot was kept in the arena, from the journal's events
// (docs/journal.md): human interventions (each carry, with its time and reason), homing walks
// (count, failures, robot time, energy and distance, per trial attempt) and trials the boundary
// guard ended.
#pragma once
#include <string>
#include "trainer/journal.h"

namespace gl::report {

struct ArenaEventCounts {
    int interventions = 0;
    int homing_walks = 0, homing_failures = 0;
    double homing_s = 0, homing_mj = 0, homing_mm = 0;
    int boundary_ends = 0;
    int falls = 0;
};

ArenaEventCounts count_arena_events(const trainer::Journal& journal);

// The HTML section (a heading, a summary paragraph, the tables of interventions and falls).
std::string arena_events_html(const trainer::Journal& journal, int attempts);

}  // namespace gl::report
