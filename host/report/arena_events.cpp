#include "report/arena_events.h"
#include <regex>
#include "report/html.h"
#include "trainer/plain_number.h"

namespace gl::report {
namespace {

// A number field of an event's JSON detail (0 when absent): the details are written by the
// session (trainer/homing.cpp) as flat objects of plain numbers.
double detail_number(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\":(-?[0-9.]+)");
    std::smatch m;
    return std::regex_search(json, m, re) ? std::stod(m[1].str()) : 0.0;
}

}  // namespace

ArenaEventCounts count_arena_events(const trainer::Journal& journal) {
    ArenaEventCounts c;
    for (const auto& e : journal.events()) {
        if (e.kind == "intervention") ++c.interventions;
        if (e.kind == "fall") ++c.falls;
        if (e.kind == "boundary") ++c.boundary_ends;
        if (e.kind == "homing") {
            ++c.homing_walks;
            if (e.detail_json.find("\"success\":false") != std::string::npos) ++c.homing_failures;
            c.homing_s += detail_number(e.detail_json, "time_s");
            c.homing_mj += detail_number(e.detail_json, "energy_mj");
            c.homing_mm += detail_number(e.detail_json, "distance_mm");
        }
    }
    return c;
}

std::string arena_events_html(const trainer::Journal& journal, int attempts) {
    using trainer::plain_number;
    const ArenaEventCounts c = count_arena_events(journal);
    const double per = attempts > 0 ? 1.0 / attempts : 0;
    std::string b =
        "<h2>Keeping the robot in the arena</h2>\n<p id=\"interventions\">Human interventions: <strong>" +
        std::to_string(c.interventions) + "</strong> (the robot carried by hand, or by the sim's " +
        "experimenter standing in for a person). Homing walks (never scored): " + std::to_string(c.homing_walks) +
        ", " + std::to_string(c.homing_failures) + " failed; " + plain_number(c.homing_s, 4) + " s, " +
        plain_number(c.homing_mj / 1000, 4) + " J and " + plain_number(c.homing_mm, 4) + " mm in all, " +
        plain_number(c.homing_s * per, 3) + " s and " + plain_number(c.homing_mj * per / 1000, 3) +
        " J per trial attempt. Trials ended by the boundary " + "guard: " + std::to_string(c.boundary_ends) + " of " +
        std::to_string(attempts) +
        ". Falls (the robot could not walk and needed a rescue): " + std::to_string(c.falls) + ".</p>\n";
    std::vector<std::vector<std::string>> rows;
    for (const auto& e : journal.events("intervention"))
        rows.push_back({html_escape(e.wall_time), html_escape(e.reason),
                        e.trial_id ? std::to_string(e.trial_id) : std::string("-"), html_escape(e.detail_json)});
    if (!rows.empty()) b += html_table("interventions-table", {"time (UTC)", "reason", "after trial", "detail"}, rows);
    std::vector<std::vector<std::string>> falls;
    for (const auto& e : journal.events("fall"))
        falls.push_back({html_escape(e.wall_time),
                         std::to_string(static_cast<int>(detail_number(e.detail_json, "gait"))),
                         e.trial_id ? std::to_string(e.trial_id) : std::string("-"), html_escape(e.reason)});
    if (!falls.empty())
        b += html_table("falls-table", {"time (UTC)", "gait of the trial before", "trial", "reason"}, falls);
    return b;
}

}  // namespace gl::report
