#include "trainer/journal.h"
#include <fcntl.h>
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include "trainer/sqlite_db.h"

namespace gl::trainer {
namespace {

constexpr const char* kFormat = "gaitlab-journal-1";

constexpr const char* kSchema = R"SQL(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE generations(generation INTEGER PRIMARY KEY, rng_state TEXT NOT NULL);
CREATE TABLE gaits(
  gait INTEGER PRIMARY KEY, generation INTEGER NOT NULL REFERENCES generations(generation),
  operator TEXT NOT NULL, parents TEXT NOT NULL, name TEXT NOT NULL,
  T_ms REAL NOT NULL, phi1 REAL NOT NULL, psi1 REAL NOT NULL, phi2 REAL NOT NULL, psi2 REAL NOT NULL,
  phi3 REAL NOT NULL, psi3 REAL NOT NULL, phi4 REAL NOT NULL, psi4 REAL NOT NULL,
  phib REAL NOT NULL, psib REAL NOT NULL, L_mm REAL NOT NULL);
CREATE TABLE trials(
  id INTEGER PRIMARY KEY AUTOINCREMENT, gait INTEGER NOT NULL REFERENCES gaits(gait),
  repeat INTEGER NOT NULL, attempt INTEGER NOT NULL, direction INTEGER NOT NULL,
  valid INTEGER NOT NULL, reason TEXT NOT NULL, non_motion INTEGER NOT NULL,
  d_mm REAL, v_mm_s REAL, lpath_mm REAL, raw_lpath_mm REAL, duration_s REAL,
  w_mj REAL, charge_mas REAL, robot_duration_s REAL, score REAL,
  samples INTEGER NOT NULL, invalid_samples INTEGER NOT NULL,
  end_reason TEXT NOT NULL, telemetry TEXT NOT NULL, track TEXT NOT NULL,
  wall_time TEXT NOT NULL DEFAULT '',
  frames_dropped INTEGER, frames_late INTEGER, latency_s REAL,
  UNIQUE(gait, repeat, attempt));
-- A repeat is scored exactly once: no trial counted twice, whatever happens around a crash.
CREATE UNIQUE INDEX one_valid_trial_per_repeat ON trials(gait, repeat) WHERE valid = 1;
)SQL";

// The parts a journal of the same format may lack because an earlier gaitlab wrote it: added
// when it is opened, so an old session resumes with the new records.
constexpr const char* kEventsTable = R"SQL(
CREATE TABLE IF NOT EXISTS events(
  id INTEGER PRIMARY KEY AUTOINCREMENT, wall_time TEXT NOT NULL, kind TEXT NOT NULL,
  reason TEXT NOT NULL, detail TEXT NOT NULL, trial_id INTEGER NOT NULL DEFAULT 0);
)SQL";

bool has_column(SqliteDb& db, const char* table, const char* column) {
    Statement st(db, (std::string("SELECT 1 FROM pragma_table_info('") + table + "') WHERE name = ?").c_str());
    st.bind(1, std::string(column));
    return st.step();
}

void upgrade(SqliteDb& db) {
    db.exec(kEventsTable);
    if (!has_column(db, "trials", "wall_time"))
        db.exec("ALTER TABLE trials ADD COLUMN wall_time TEXT NOT NULL DEFAULT ''");
    // The camera per trial; NULL in the rows written before.
    for (const char* c : {"frames_dropped INTEGER", "frames_late INTEGER", "latency_s REAL"}) {
        const std::string def(c);
        if (!has_column(db, "trials", def.substr(0, def.find(' ')).c_str()))
            db.exec(("ALTER TABLE trials ADD COLUMN " + def).c_str());
    }
}

void configure(SqliteDb& db) {
    db.exec("PRAGMA journal_mode=WAL");
    db.exec("PRAGMA synchronous=FULL");
    db.exec("PRAGMA foreign_keys=ON");
}

std::string meta(SqliteDb& db, const char* key) {
    Statement st(db, "SELECT value FROM meta WHERE key = ?");
    st.bind(1, std::string(key));
    if (!st.step()) throw JournalError(db.path() + ": not a gaitlab journal (no meta '" + key + "')");
    return st.column_text(0);
}

// Serialises the track compactly and exactly enough (%.17g round-trips doubles).
std::string encode_track(const Track& t) {
    std::string s;
    char buf[128];
    for (const auto& p : t) {
        std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%d\n", p.t_s, p.x_mm, p.y_mm, p.valid ? 1 : 0);
        s += buf;
    }
    return s;
}

}  // namespace

std::string join_parents(const std::vector<int>& parents) {
    std::string s;
    for (std::size_t i = 0; i < parents.size(); ++i) s += (i ? ";" : "") + std::to_string(parents[i]);
    return s;
}

std::vector<int> split_parents(const std::string& text) {
    std::vector<int> out;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t semi = text.find(';', pos);
        std::string f = text.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
        std::size_t used = 0;
        int v = std::stoi(f, &used);
        if (used != f.size()) throw std::invalid_argument("bad parent list '" + text + "'");
        out.push_back(v);
        if (semi == std::string::npos) break;
        pos = semi + 1;
    }
    return out;
}

Journal::Journal(std::unique_ptr<SqliteDb> db) : db_(std::move(db)) {}
Journal::Journal(Journal&&) noexcept = default;
Journal& Journal::operator=(Journal&&) noexcept = default;
Journal::~Journal() = default;

Journal Journal::create(const std::string& path, const std::string& session_text, const std::string& session_source) {
    if (std::filesystem::exists(path)) throw JournalError(path + ": journal already exists (resume it instead)");
    // Built under a temporary name and renamed into place once complete, so a crash during
    // creation never leaves a half-made journal that a resume would trip over.
    const std::string tmp = path + ".creating";
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(tmp + suffix);
    {
        SqliteDb db(tmp, true);
        db.exec("PRAGMA synchronous=FULL");
        db.exec("BEGIN IMMEDIATE");
        db.exec(kSchema);
        db.exec(kEventsTable);
        for (auto [k, v] : {std::pair<const char*, const std::string*>{"format", nullptr},
                            {"session_text", &session_text},
                            {"session_source", &session_source}}) {
            Statement st(db, "INSERT INTO meta(key, value) VALUES(?, ?)");
            st.bind(1, std::string(k)).bind(2, v ? *v : std::string(kFormat)).run();
        }
        db.exec("COMMIT");
    }  // closed: rollback journal deleted, the file is complete on disk
    std::filesystem::rename(tmp, path);
    // Make the rename itself durable (power loss, not just a killed process).
    std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
    int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
    return open(path);
}

Journal Journal::open(const std::string& path) {
    if (!std::filesystem::exists(path)) throw JournalError(path + ": no journal here");
    auto db = std::make_unique<SqliteDb>(path, false);
    configure(*db);
    std::string format;
    try {
        format = meta(*db, "format");
    } catch (const JournalError&) {
        throw JournalError(path + ": not a gaitlab journal");
    }
    if (format != kFormat) throw JournalError(path + ": journal format '" + format + "', expected " + kFormat);
    upgrade(*db);
    return Journal(std::move(db));
}

const std::string& Journal::path() const { return db_->path(); }
std::string Journal::session_text() const { return meta(*db_, "session_text"); }
std::string Journal::session_source() const { return meta(*db_, "session_source"); }

void Journal::commit_generation(int generation, const std::vector<JournalGait>& gaits, const std::string& rng_state) {
    db_->exec("BEGIN IMMEDIATE");
    try {
        Statement g(*db_, "INSERT INTO generations(generation, rng_state) VALUES(?, ?)");
        g.bind(1, generation).bind(2, rng_state).run();
        for (const auto& jg : gaits) {
            Statement st(*db_,
                         "INSERT INTO gaits(gait, generation, operator, parents, name, T_ms, phi1, psi1, phi2, psi2, "
                         "phi3, psi3, phi4, psi4, phib, psib, L_mm) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
            st.bind(1, jg.gait)
                .bind(2, generation)
                .bind(3, std::string(to_string(jg.op)))
                .bind(4, join_parents(jg.parents))
                .bind(5, jg.name);
            for (std::size_t i = 0; i < kGeneCount; ++i) st.bind(6 + static_cast<int>(i), jg.genes[i]);
            st.run();
        }
        db_->exec("COMMIT");
    } catch (...) {
        db_->exec("ROLLBACK");
        throw;
    }
}

int64_t Journal::commit_trial(const TrialRecord& r) {
    Statement st(*db_,
                 "INSERT INTO trials(gait, repeat, attempt, direction, valid, reason, non_motion, d_mm, v_mm_s, "
                 "lpath_mm, raw_lpath_mm, duration_s, w_mj, charge_mas, robot_duration_s, score, samples, "
                 "invalid_samples, end_reason, telemetry, track, wall_time, frames_dropped, frames_late, latency_s) "
                 "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    const auto& m = r.metrics;
    st.bind(1, r.label.gait)
        .bind(2, r.label.repeat)
        .bind(3, r.label.attempt)
        .bind(4, r.label.direction)
        .bind(5, r.valid ? 1 : 0)
        .bind(6, r.reason)
        .bind(7, r.non_motion ? 1 : 0)
        .bind(8, m.d_mm)
        .bind(9, m.v_mm_s)
        .bind(10, m.lpath_mm)
        .bind(11, m.raw_lpath_mm)
        .bind(12, m.duration_s)
        .bind(13, r.w_mj)
        .bind(14, r.charge_mas)
        .bind(15, r.robot_duration_s)
        .bind(16, r.score)
        .bind(17, m.samples)
        .bind(18, m.invalid_samples)
        .bind(19, r.end_reason)
        .bind(20, r.telemetry)
        .bind(21, encode_track(r.track))
        .bind(22, r.wall_time)
        .bind(23, r.frames_dropped)
        .bind(24, r.frames_late);
    if (std::isfinite(r.latency_s)) st.bind(25, r.latency_s);  // unbound: NULL, not measured
    st.run();  // a single INSERT outside BEGIN is its own durable transaction
    return db_->last_insert_rowid();
}

int64_t Journal::commit_event(const JournalEvent& e) {
    if (e.kind.empty()) throw JournalError(db_->path() + ": an event needs a kind");
    Statement st(*db_, "INSERT INTO events(wall_time, kind, reason, detail, trial_id) VALUES(?,?,?,?,?)");
    st.bind(1, e.wall_time.empty() ? utc_timestamp() : e.wall_time)
        .bind(2, e.kind)
        .bind(3, e.reason)
        .bind(4, e.detail_json.empty() ? std::string("{}") : e.detail_json)
        .bind(5, e.trial_id);
    st.run();
    return db_->last_insert_rowid();
}

namespace {
std::vector<JournalEvent> read_events(SqliteDb& db, const std::string* kind) {
    Statement st(db, kind
                         ? "SELECT id, wall_time, kind, reason, detail, trial_id FROM events WHERE kind = ? ORDER BY id"
                         : "SELECT id, wall_time, kind, reason, detail, trial_id FROM events ORDER BY id");
    if (kind) st.bind(1, *kind);
    std::vector<JournalEvent> out;
    while (st.step())
        out.push_back({st.column_int(0), st.column_text(1), st.column_text(2), st.column_text(3), st.column_text(4),
                       st.column_int(5)});
    return out;
}
}  // namespace

std::vector<JournalEvent> Journal::events() const { return read_events(*db_, nullptr); }
std::vector<JournalEvent> Journal::events(const std::string& kind) const { return read_events(*db_, &kind); }

int Journal::planned_generations() const {
    Statement st(*db_, "SELECT COALESCE(MAX(generation), 0) FROM generations");
    st.step();
    return static_cast<int>(st.column_int(0));
}

std::optional<std::string> Journal::rng_state_after(int generation) const {
    Statement st(*db_, "SELECT rng_state FROM generations WHERE generation = ?");
    st.bind(1, generation);
    if (!st.step()) return std::nullopt;
    return st.column_text(0);
}

std::vector<JournalGait> Journal::gaits() const {
    Statement st(*db_,
                 "SELECT gait, generation, operator, parents, name, T_ms, phi1, psi1, phi2, psi2, phi3, psi3, "
                 "phi4, psi4, phib, psib, L_mm FROM gaits ORDER BY gait");
    std::vector<JournalGait> out;
    while (st.step()) {
        JournalGait g;
        g.gait = static_cast<int>(st.column_int(0));
        g.generation = static_cast<int>(st.column_int(1));
        g.op = operator_from_string(st.column_text(2));
        g.parents = split_parents(st.column_text(3));
        g.name = st.column_text(4);
        for (std::size_t i = 0; i < kGeneCount; ++i) g.genes[i] = st.column_double(5 + static_cast<int>(i));
        out.push_back(std::move(g));
    }
    return out;
}

std::vector<JournalTrial> Journal::trials() const {
    Statement st(*db_,
                 "SELECT t.id, g.generation, t.gait, t.repeat, t.attempt, t.direction, t.valid, t.reason, "
                 "t.non_motion, t.d_mm, t.v_mm_s, t.lpath_mm, t.raw_lpath_mm, t.duration_s, t.w_mj, t.charge_mas, "
                 "t.robot_duration_s, t.score, t.samples, t.invalid_samples, t.end_reason, t.telemetry, t.wall_time, "
                 "t.frames_dropped, t.frames_late, t.latency_s "
                 "FROM trials t JOIN gaits g ON g.gait = t.gait ORDER BY t.id");
    std::vector<JournalTrial> out;
    while (st.step()) {
        JournalTrial t;
        t.id = st.column_int(0);
        t.label = {static_cast<int>(st.column_int(1)), static_cast<int>(st.column_int(2)),
                   static_cast<int>(st.column_int(3)), static_cast<int>(st.column_int(4)),
                   static_cast<int>(st.column_int(5))};
        t.valid = st.column_int(6) != 0;
        t.reason = st.column_text(7);
        t.non_motion = st.column_int(8) != 0;
        t.d_mm = st.column_double(9);
        t.v_mm_s = st.column_double(10);
        t.lpath_mm = st.column_double(11);
        t.raw_lpath_mm = st.column_double(12);
        t.duration_s = st.column_double(13);
        t.w_mj = st.column_double(14);
        t.charge_mas = st.column_double(15);
        t.robot_duration_s = st.column_double(16);
        t.score = st.column_double(17);
        t.samples = static_cast<int>(st.column_int(18));
        t.invalid_samples = static_cast<int>(st.column_int(19));
        t.end_reason = st.column_text(20);
        t.telemetry = st.column_text(21);
        t.wall_time = st.column_text(22);
        if (!st.column_null(23)) t.frames_dropped = st.column_int(23);
        if (!st.column_null(24)) t.frames_late = st.column_int(24);
        if (!st.column_null(25)) t.latency_s = st.column_double(25);
        out.push_back(std::move(t));
    }
    return out;
}

Track Journal::track(int64_t trial_id) const {
    Statement st(*db_, "SELECT track FROM trials WHERE id = ?");
    st.bind(1, trial_id);
    if (!st.step()) throw JournalError(db_->path() + ": no trial " + std::to_string(trial_id));
    Track t;
    std::string text = st.column_text(0);
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        std::string line = text.substr(pos, nl - pos);
        vision::PoseSample p;
        int valid = 0;
        if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%d", &p.t_s, &p.x_mm, &p.y_mm, &valid) != 4)
            throw JournalError(db_->path() + ": trial " + std::to_string(trial_id) + ": corrupt track line");
        p.valid = valid != 0;
        t.push_back(p);
        if (nl == std::string::npos) break;
        pos = nl + 1;
    }
    return t;
}

}  // namespace gl::trainer
