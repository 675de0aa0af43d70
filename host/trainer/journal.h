// The crash-safe trial journal (SQLite, WAL, synchronous=FULL): the session's source of truth.
// It holds the session file text it was started with, every generation's planned gaits
// (genes, operator, parents) together with the RNG state after planning (one transaction),
// and every trial attempt (one transaction each): per-repeat track, energy, score, validity and
// reason, firmware telemetry summary, and the wall-clock time it started), and the session's
// events (below). A session killed at any point resumes from here.
#pragma once
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "trainer/generation_planner.h"
#include "trainer/journal_error.h"
#include "trainer/trial_runner.h"
#include "trainer/wall_time.h"

namespace gl::trainer {

class SqliteDb;

struct JournalGait {
    int gait = 0;        // session-wide, 1-based
    int generation = 0;  // 1-based
    Operator op = Operator::random;
    std::vector<int> parents;
    std::string name;  // named gaits only
    Genes genes;
};

// One journaled attempt (the track is loaded separately, it is large).
struct JournalTrial {
    int64_t id = 0;  // insertion order
    TrialLabel label;
    bool valid = false;
    std::string reason;
    bool non_motion = false;
    double d_mm = 0, v_mm_s = 0, lpath_mm = 0, raw_lpath_mm = 0, duration_s = 0;
    double w_mj = 0, charge_mas = 0, robot_duration_s = 0, score = 0;
    int samples = 0, invalid_samples = 0;
    std::string end_reason, telemetry;
    std::string wall_time;  // when the attempt started (UTC, ISO 8601); empty in older journals
    // The camera during the attempt (TrialRecord); -1 and NaN in older journals.
    int64_t frames_dropped = -1, frames_late = -1;
    double latency_s = NAN;
};

// Something that happened around the trials, for the operator and the report: a human
// intervention, a homing walk, a pause and its resume, a fault. One row each, committed as it
// happens, with the wall-clock time (UTC, ISO 8601 with milliseconds).
struct JournalEvent {
    int64_t id = 0;         // insertion order
    std::string wall_time;  // filled in by commit_event when empty
    // What happened; the kinds the session writes are listed in docs/journal.md
    // (intervention, homing, pause, resume, fault, boundary, session_start, session_end, ...).
    std::string kind;
    std::string reason;       // one line for people, e.g. "battery low: 6.41 V"
    std::string detail_json;  // a JSON object with the figures ("{}" when there are none)
    int64_t trial_id = 0;     // the trial it belongs to (0: none)
};

class Journal {
public:
    // Creates a new journal file (error if it exists) holding the session text.
    static Journal create(const std::string& path, const std::string& session_text, const std::string& session_source);
    // Opens an existing journal (error if missing or not a gaitlab journal).
    static Journal open(const std::string& path);
    Journal(Journal&&) noexcept;
    Journal& operator=(Journal&&) noexcept;
    ~Journal();

    const std::string& path() const;
    std::string session_text() const;
    std::string session_source() const;

    void commit_generation(int generation, const std::vector<JournalGait>& gaits, const std::string& rng_state_after);
    int64_t commit_trial(const TrialRecord& rec);  // returns the trial's id
    // Returns the event's id. A JournalEvent with an empty wall_time gets utc_timestamp().
    int64_t commit_event(const JournalEvent& event);

    int planned_generations() const;
    std::optional<std::string> rng_state_after(int generation) const;
    std::vector<JournalGait> gaits() const;
    std::vector<JournalTrial> trials() const;
    std::vector<JournalEvent> events() const;
    std::vector<JournalEvent> events(const std::string& kind) const;  // of one kind, in order
    Track track(int64_t trial_id) const;

private:
    explicit Journal(std::unique_ptr<SqliteDb> db);
    std::unique_ptr<SqliteDb> db_;
};

std::string join_parents(const std::vector<int>& parents);  // "3;7"
std::vector<int> split_parents(const std::string& text);    // throws on bad text

}  // namespace gl::trainer
