#include "trainer/fault_supervisor.h"
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include "trainer/plain_number.h"

namespace gl::trainer {

using nlohmann::json;

namespace {

// What ends a pause by itself, for people (status file, console, notification).
std::string clears_text(Condition c, const config::FaultConfig& f) {
    std::string auto_retry = f.auto_retry_s > 0
                                 ? "a new try after " + plain_number(f.auto_retry_s, 6) + " s, or the operator"
                                 : "the operator only (gaitlab resume-paused DIR)";
    switch (c) {
    case Condition::camera: return "frames from the camera again (reopened with back-off)";
    case Condition::led_not_visible: return "the LED seen again in the arena";
    case Condition::board: return "the board answering again (searched by port and USB serial)";
    case Condition::battery:
        return "the supply at rest at or above " + plain_number(f.battery_resume_mv / 1000, 4) + " V for " +
               plain_number(f.battery_recover_s, 4) + " s (swap the battery)";
    case Condition::jammed:
    case Condition::fallen:
    case Condition::repeated_failures: return auto_retry;
    case Condition::operator_pause: return "the operator only (gaitlab resume-paused DIR)";
    case Condition::none: break;
    }
    return "";
}

json identity_json(const BoardIdentity& b) {
    return json{{"port", b.port},
                {"robot_id", b.robot_id},
                {"boot_counter", b.boot_counter},
                {"fw_version", b.fw_version},
                {"reset_cause", b.reset_cause},
                {"usb_serial", b.usb_serial},
                {"usb_vid", b.usb_vid},
                {"usb_pid", b.usb_pid}};
}

}  // namespace

FaultSupervisor::FaultSupervisor(const config::SessionConfig& cfg, Journal& journal, vision::PoseStream& poses,
                                 SupervisorParts parts)
    : cfg_(cfg), journal_(journal), poses_(poses), parts_(parts), policy_(cfg.faults), battery_(cfg.faults) {
    if (!parts_.clock) throw std::invalid_argument("FaultSupervisor needs a clock");
    status_.generations = cfg.ga.generations;
    status_.repeats = cfg.trial.repeats;
    set_state("starting");
}

void FaultSupervisor::say(const std::string& line) {
    if (parts_.progress) parts_.progress->message(line);
}

void FaultSupervisor::publish() {
    status_.updated = parts_.clock->wall_time();
    if (parts_.observer) parts_.observer->status_changed(status_);
}

void FaultSupervisor::set_state(const std::string& state) {
    if (status_.state != state || status_.since.empty()) status_.since = parts_.clock->wall_time();
    status_.state = state;
    if (state != "paused") {
        status_.pause_condition.clear();
        status_.pause_reason.clear();
        status_.pause_clears.clear();
        status_.next_check.clear();
    }
    publish();
}

int64_t FaultSupervisor::journal(const std::string& kind, const std::string& reason, const std::string& detail_json,
                                 int64_t trial_id) {
    JournalEvent e;
    e.wall_time = parts_.clock->wall_time();
    e.kind = kind;
    e.reason = reason;
    e.detail_json = detail_json;
    e.trial_id = trial_id;
    e.id = journal_.commit_event(e);
    if (kind == "fault") {
        status_.last_fault = reason;
        status_.last_fault_time = e.wall_time;
    }
    if (parts_.observer) parts_.observer->event(e);
    return e.id;
}

bool FaultSupervisor::frames_ok(std::string& why, Condition& c) {
    const double timeout = cfg_.trial.pose_timeout_s;
    poses_.flush();
    vision::PoseSample s;
    if (!poses_.next(s, timeout)) {
        why = "camera: no frame for " + plain_number(timeout, 3) + " s";
        c = Condition::camera;
        return false;
    }
    // Frames come; the LED must be seen within the same time before a trial starts.
    const double t0 = s.t_s;
    while (!s.valid) {
        if (!poses_.next(s, timeout)) {
            why = "camera: frames stopped";
            c = Condition::camera;
            return false;
        }
        if (s.t_s - t0 > timeout && !s.valid) {
            why = "LED not seen for " + plain_number(timeout, 3) + " s before the trial (robot out of view or fallen)";
            c = Condition::led_not_visible;
            return false;
        }
    }
    return true;
}

bool FaultSupervisor::check_rig(Pause& out) {
    if (parts_.probe) {
        BoardCheck b = parts_.probe->check_board();
        if (!b.ok) {
            out = {Condition::board, "board: " + b.error, json{{"fault", "link"}, {"error", b.error}}.dump()};
            return false;
        }
        if (b.reconnected) {
            json d{{"fault", "link"}, {"board", identity_json(b.identity)}, {"port_changed", b.port_changed}};
            journal("fault", "board found again on " + b.identity.port + (b.port_changed ? " (new port)" : ""),
                    d.dump());
            ++status_.faults["link"];
        }
        // A reset between trials spoils no trial, but says something (a brown-out: the battery).
        const long resets = b.identity.resets_seen;
        if (resets_seen_ >= 0 && resets > resets_seen_) {
            resets_seen_ = resets;
            const std::string cause = b.identity.reset_cause.empty() ? "unknown" : b.identity.reset_cause;
            json d{{"fault", "board_reset"}, {"board", identity_json(b.identity)}};
            std::string reason = "board reset between trials (reset cause " + cause + ")";
            if (cause == "brown_out") {
                reason += ": the supply sagged";
                d["pause"] = "battery";
                out = {Condition::battery, reason, d.dump()};
                return false;
            }
            journal("fault", reason, d.dump());
            ++status_.faults["board_reset"];
            say("FAULT (board_reset): " + reason);
        }
        resets_seen_ = resets;
    }
    std::string why;
    Condition c = Condition::none;
    if (!frames_ok(why, c)) {
        out = {c, why, json{{"fault", c == Condition::camera ? "camera" : "led_lost"}}.dump()};
        return false;
    }
    if (parts_.probe) {
        auto now = parts_.probe->battery();
        auto low = battery_.check(now);
        if (low && now && now->servos_on && parts_.clock) {
            // The trend under load says the pack is running out, but the load voltage also moves
            // with the gait: the supply at rest decides. A pack that reads as a fresh one with the
            // servos released is not running out (the trend starts again); anything else pauses.
            parts_.probe->release_servos();
            parts_.clock->sleep_s(cfg_.faults.check_period_s);
            auto rest = parts_.probe->battery();
            if (rest && !rest->servos_on && rest->bus_mv >= cfg_.faults.battery_resume_mv) {
                if (parts_.progress)
                    parts_.progress->message("battery check: " + plain_number(rest->bus_mv / 1000, 3) +
                                             " V at rest, the trend under load was the gaits'");
                battery_.reset();
                low.reset();
            }
        }
        if (low) {
            json d{{"fault", "battery"}};
            if (now) d["bus_mv"] = now->bus_mv, d["servos_on"] = now->servos_on;
            double next = battery_.predicted_next_min_mv();
            if (std::isfinite(next)) d["predicted_min_mv"] = std::lround(next);
            out = {Condition::battery, *low, d.dump()};
            return false;
        }
    }
    return true;
}

bool FaultSupervisor::before_trial(const Progress& p, const TrialLabel& label) {
    status_.generation = label.generation;
    status_.gait = label.gait;
    status_.repeat = label.repeat;
    status_.attempt = label.attempt;
    status_.direction = label.direction;
    status_.trials_done = p.trials_done;
    status_.trials_total = p.trials_total;
    while (true) {
        if (stop_.load()) return false;
        OperatorRequest req = parts_.control ? parts_.control->poll() : OperatorRequest::none;
        if (req == OperatorRequest::stop) {
            stop_.store(true);
            return false;
        }
        if (req == OperatorRequest::pause) pending_ = Pause{Condition::operator_pause, "paused by the operator", "{}"};
        Pause p2;
        if (pending_) {
            p2 = *pending_;
            pending_.reset();
        } else if (check_rig(p2)) {
            set_state("running");
            return true;
        } else {
            // Found before the trial: a fault of its own (no trial to attach it to).
            json d = json::parse(p2.detail_json);
            journal("fault", p2.reason, p2.detail_json);
            ++status_.faults[d.value("fault", std::string("other"))];
            say("FAULT: " + p2.reason);
        }
        if (!wait_paused(p2)) return false;
    }
}

double FaultSupervisor::first_check_s(Condition c) const {
    const auto& f = cfg_.faults;
    switch (c) {
    case Condition::camera:
    case Condition::board: return f.retry_min_s;
    case Condition::led_not_visible:
    case Condition::battery: return f.check_period_s;
    case Condition::jammed:
    case Condition::fallen:
    case Condition::repeated_failures: return f.auto_retry_s > 0 ? f.auto_retry_s : -1;
    case Condition::operator_pause:
    case Condition::none: break;
    }
    return -1;  // never by itself
}

bool FaultSupervisor::cleared(Condition c, std::string& how, double& backoff_s) {
    const auto& f = cfg_.faults;
    switch (c) {
    case Condition::camera: {
        backoff_s = std::min(backoff_s * 2, f.retry_max_s);
        std::string why;
        if (parts_.probe && !parts_.probe->reopen_camera(why)) return false;
        Condition cc = Condition::none;
        if (!frames_ok(why, cc) && cc == Condition::camera) return false;
        how = "camera delivers frames again";
        return true;
    }
    case Condition::led_not_visible: {
        std::string why;
        Condition cc = Condition::none;
        if (!frames_ok(why, cc)) return false;
        how = "LED seen again";
        return true;
    }
    case Condition::board: {
        backoff_s = std::min(backoff_s * 2, f.retry_max_s);
        if (!parts_.probe) return true;
        BoardCheck b = parts_.probe->check_board();
        if (!b.ok) return false;
        how = "board answers on " + b.identity.port + (b.port_changed ? " (new port)" : "") +
              (b.identity.reset_cause.empty() ? "" : ", reset cause " + b.identity.reset_cause);
        return true;
    }
    case Condition::battery: {
        if (!parts_.probe) return true;
        auto now = parts_.probe->battery();
        if (!battery_.recovered(now, parts_.clock->now_s())) return false;
        how = "battery reads " + plain_number(now->bus_mv / 1000, 3) + " V at rest";
        return true;
    }
    case Condition::jammed:
    case Condition::fallen:
    case Condition::repeated_failures:
        how = "trying again after " + plain_number(f.auto_retry_s, 6) + " s";
        return true;
    case Condition::operator_pause:
    case Condition::none: break;
    }
    return false;
}

bool FaultSupervisor::person_needed(const std::string& reason, const std::function<void()>& carry) {
    Pause p;
    p.condition = Condition::fallen;
    p.reason = "the robot needs a person: " + reason;
    return wait_paused(p, carry);
}

bool FaultSupervisor::wait_paused(const Pause& p, const std::function<void()>& carry) {
    Condition c = p.condition;
    if (parts_.probe) parts_.probe->release_servos();
    const auto& f = cfg_.faults;
    status_.pause_condition = to_string(c);
    status_.pause_reason = p.reason;
    status_.pause_clears = clears_text(c, f);
    ++status_.pauses;
    double first = first_check_s(c);
    const double t0 = parts_.clock->now_s();
    double next = first >= 0 ? t0 + first : -1;
    double backoff = f.retry_min_s;
    bool operator_hold = c == Condition::operator_pause;
    int checks = 0;
    status_.next_check = next >= 0 ? plain_number(next - t0, 4) + " s" : "";
    set_state("paused");  // first, so the pause's observers see the paused status
    {
        json d = json::parse(p.detail_json);
        d["condition"] = to_string(c);
        d["clears"] = status_.pause_clears;
        d["gait"] = status_.gait;
        d["repeat"] = status_.repeat;
        d["servos_released"] = parts_.probe != nullptr;
        journal("pause", p.reason, d.dump());
    }
    say("PAUSED (" + std::string(to_string(c)) + "): " + p.reason + "; goes on at: " + status_.pause_clears);

    auto resume = [&](const std::string& how, bool by_operator) {
        json d{{"condition", to_string(c)},
               {"how", by_operator ? "operator" : "cleared"},
               {"paused_s", std::lround((parts_.clock->now_s() - t0) * 1000) / 1000.0},
               {"checks", checks}};
        ++status_.resumes;
        set_state("running");
        journal("resume", how, d.dump());
        say("RESUMED (" + std::string(to_string(c)) + "): " + how);
        // The robot was looked at, or the condition cleared: streaks start over.
        policy_.reset_streaks();
        if (c == Condition::battery || by_operator) battery_.reset();
    };

    if (carry) {
        carry();
        resume("carried back by the sim world's experimenter", false);
        return true;
    }
    if (carry) {
        carry();
        resume("carried back by the sim world's experimenter", false);
        return true;
    }
    while (true) {
        if (stop_.load()) return false;
        OperatorRequest req = parts_.control ? parts_.control->poll() : OperatorRequest::none;
        if (req == OperatorRequest::stop) {
            stop_.store(true);
            return false;
        }
        if (req == OperatorRequest::resume) {
            resume("resumed by the operator", true);
            return true;
        }
        if (req == OperatorRequest::pause && !operator_hold) {
            operator_hold = true;  // the operator holds it: no automatic resume
            status_.pause_clears = clears_text(Condition::operator_pause, f);
            status_.next_check.clear();
            publish();
        }
        double now = parts_.clock->now_s();
        if (!operator_hold && next >= 0 && now >= next) {
            ++checks;
            std::string how;
            if (cleared(c, how, backoff)) {
                resume(how, false);
                return true;
            }
            // Camera and board: each try waits twice as long as the one before (up to retry_max_s).
            const double delay = c == Condition::camera || c == Condition::board ? backoff : f.check_period_s;
            next = now + delay;
            status_.next_check = plain_number(delay, 4) + " s";
            publish();
        }
        double wait = parts_.poll_s;
        if (!operator_hold && next >= 0) wait = std::min(wait, std::max(0.0, next - now));
        parts_.clock->sleep_s(std::max(wait, 1e-3));
    }
}

void FaultSupervisor::after_trial(TrialRecord& rec) {
    last_label_ = rec.label;
    battery_.trial_finished(rec.telemetry);
    last_verdict_ = policy_.classify(rec);
    if (last_verdict_.invalidate && rec.valid) {
        rec.valid = false;
        rec.score = 0;
        rec.reason = last_verdict_.reason;
    }
}

void FaultSupervisor::trial_committed(const TrialRecord& rec, int64_t trial_id) {
    ++status_.attempts;
    if (rec.valid) {
        ++status_.valid;
        ++status_.trials_done;
    } else ++status_.invalid;
    const Verdict& v = last_verdict_;
    if (v.fault != FaultKind::none) {
        json d{{"fault", to_string(v.fault)},  {"gait", rec.label.gait},       {"repeat", rec.label.repeat},
               {"attempt", rec.label.attempt}, {"end_reason", rec.end_reason}, {"telemetry", rec.telemetry}};
        if (v.in_a_row > 0) d["in_a_row"] = v.in_a_row;
        for (const char* k : {"min_bus_mv", "mean_bus_mv"})
            if (auto mv = BatteryMonitor::summary_figure(rec.telemetry, k)) d[k] = *mv;
        Condition pause = v.pause;
        std::string reason = v.reason;
        if (v.fault == FaultKind::board_reset && parts_.probe) {
            BoardIdentity b = parts_.probe->board_identity();
            resets_seen_ = b.resets_seen;  // journaled here, not again before the next trial
            d["board"] = identity_json(b);
            reason += " (reset cause " + (b.reset_cause.empty() ? std::string("unknown") : b.reset_cause) + ")";
            // A brown-out is the servo supply sagging below what the chip needs: the battery.
            if (b.reset_cause == "brown_out") {
                pause = Condition::battery;
                reason += ": the supply sagged";
            }
        }
        if (pause != Condition::none) d["pause"] = to_string(pause);
        journal("fault", reason, d.dump(), trial_id);
        ++status_.faults[to_string(v.fault)];
        say("FAULT (" + std::string(to_string(v.fault)) + "): " + reason);
        if (pause != Condition::none) pending_ = Pause{pause, reason, d.dump()};
    }
    publish();
}

void FaultSupervisor::repeated_failures(const TrialLabel& label, int attempts, const std::string& last_reason) {
    const std::string reason = "gait " + std::to_string(label.gait) + " repeat " + std::to_string(label.repeat) + ": " +
                               std::to_string(attempts) + " invalid attempts in a row (last: " + last_reason + ")";
    if (!pending_)
        pending_ = Pause{Condition::repeated_failures, reason,
                         json{{"gait", label.gait}, {"repeat", label.repeat}, {"attempts", attempts}}.dump()};
}

void FaultSupervisor::finished(const std::string& state, const std::string& message) {
    if (parts_.probe) parts_.probe->release_servos();
    status_.message = message;
    set_state(state);
}

}  // namespace gl::trainer
