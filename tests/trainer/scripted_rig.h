// A scripted robot + camera + rig probe for the fault-handling tests, in simulated time: every
// pose sample advances a FakeClock by one frame, every pause wait by what it sleeps, and the
// test changes the world (camera unplugged, battery swapped, board back on another port) at
// chosen clock times through FakeClock::on_time. Attempts follow a script by attempt number.
#pragma once
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>
#include "trainer/rig_probe.h"
#include "trainer/robot_interface.h"
#include "trainer/session_clock.h"
#include "trainer/session_status.h"
#include "trainer/wall_time.h"
#include "vision/pose_stream.h"

namespace gl::trainer::test {

struct FakeClock : Clock {
    double t = 0;
    std::function<void(double)> on_time;  // called after every advance
    double now_s() override { return t; }
    void sleep_s(double s) override { advance(s); }
    std::string wall_time() override {
        using namespace std::chrono;
        return utc_timestamp(system_clock::time_point{milliseconds(1797728400000LL + std::llround(t * 1000))});
    }
    void advance(double s) {
        t += s;
        if (on_time) on_time(t);
    }
};

// How one attempt goes.
// bad_energy: a measurement failure no fault explains (the energy sensor reads 0).
enum class Act { move, still, low_battery, link_lost, board_reset, over_current, led_lost, bad_energy };

struct World {
    bool camera_alive = true;    // frames arrive
    bool camera_plugged = true;  // a reopen brings the frames back
    bool led_visible = true;     // outside trials
    bool connected = true;       // the link answers
    bool board_present = true;   // the board can be found again
    std::string port = "/dev/ttyACM0";
    std::string port_after_reconnect;  // non-empty: the board comes back under this name
    std::string reset_cause = "power_on";
    long resets = 0;                // resets the host noticed (HELLOs)
    double bus_mv = 5000;           // at rest
    double sag_mv = 300;            // under load, on average (its minimum 250 mV lower)
    double drain_mv_per_trial = 0;  // the battery empties
    bool servos_on = false;
};

class ScriptedRig : public TrialRobot, public vision::PoseStream, public RigProbe {
public:
    explicit ScriptedRig(FakeClock& clock) : clock_(clock) {}
    World world;
    std::map<int, Act> script;  // by attempt number over the run (1-based); default: move
    int attempts = 0, releases = 0, reopens = 0, board_checks = 0;
    std::vector<double> reopen_times, board_check_times;
    std::vector<int> started_at_attempt;  // attempt numbers that reached START_TRIAL

    // TrialRobot
    void hold_start_pose(double) override {
        if (!world.connected) throw TrialFailure("link lost: not connected (scripted)");
        world.servos_on = true;
    }
    void set_gait(const Genes& g) override { T_s_ = g.T_ms() / 1000.0; }
    void start_trial(int cycles, int) override {
        ++attempts;
        act_ = script.contains(attempts) ? script[attempts] : Act::move;
        if (!world.connected) throw TrialFailure("link lost: not connected (scripted)");
        started_at_attempt.push_back(attempts);
        running_ = true;
        t0_ = clock_.t;
        trial_s_ = cycles * T_s_;
    }
    TrialOutcome wait_trial_done(double) override {
        running_ = false;
        TrialOutcome o;
        o.energy_mj = 900;
        o.duration_s = trial_s_;
        o.end_reason = "completed";
        o.telemetry = "frames=100 mean_ma=400 peak_ma=800 min_bus_mv=" +
                      std::to_string(static_cast<int>(world.bus_mv - world.sag_mv - 250)) +
                      " mean_bus_mv=" + std::to_string(static_cast<int>(world.bus_mv - world.sag_mv));
        world.bus_mv -= world.drain_mv_per_trial;
        switch (act_) {
        case Act::low_battery:
            o.end_reason = "low_battery";
            o.failure = "trial ended by the firmware: low_battery";
            break;
        case Act::link_lost: world.connected = false; throw TrialFailure("link lost during the trial");
        case Act::bad_energy: o.energy_mj = 0; break;
        case Act::board_reset:
            ++world.resets;
            o.failure = "board reset during the trial";
            break;
        case Act::over_current:
            o.end_reason = "over_current";
            o.failure = "over-current: the firmware ended the trial (EVENT over_current 3100 mA)";
            break;
        default: break;
        }
        return o;
    }
    void stop() noexcept override { running_ = false; }

    // PoseStream: one sample per 1/30 s of clock time.
    bool next(vision::PoseSample& out, double timeout_s) override {
        if (!world.camera_alive) {
            clock_.advance(timeout_s);
            return false;
        }
        clock_.advance(1.0 / 30);
        out.t_s = clock_.t;
        out.valid = world.led_visible;
        out.x_mm = 300;
        out.y_mm = 200;
        if (running_) {
            const double dt = clock_.t - t0_;
            if (act_ != Act::still) out.x_mm += 40 * dt;
            if (act_ == Act::led_lost && dt > 1) out.valid = false;
        }
        return true;
    }
    void flush() override {}

    // RigProbe
    BoardCheck check_board() override {
        ++board_checks;
        board_check_times.push_back(clock_.t);
        BoardCheck b;
        if (!world.connected) {
            if (!world.board_present) {
                b.error = "no board on " + world.port + " and none with its USB serial";
                return b;
            }
            world.connected = true;
            b.reconnected = true;
            if (!world.port_after_reconnect.empty() && world.port_after_reconnect != world.port) {
                world.port = world.port_after_reconnect;
                b.port_changed = true;
            }
        }
        b.ok = true;
        b.identity = board_identity();
        return b;
    }
    BoardIdentity board_identity() override {
        BoardIdentity b;
        b.port = world.port;
        b.robot_id = 7;
        b.reset_cause = world.reset_cause;
        b.usb_serial = "A1B2C3";
        b.resets_seen = world.resets;
        return b;
    }
    std::optional<BatteryReading> battery() override {
        return BatteryReading{world.bus_mv - (world.servos_on ? 50 : 0), world.servos_on};
    }
    bool reopen_camera(std::string& why) override {
        ++reopens;
        reopen_times.push_back(clock_.t);
        if (!world.camera_plugged) {
            why = "no such device (scripted)";
            return false;
        }
        world.camera_alive = true;
        return true;
    }
    void release_servos() noexcept override {
        ++releases;
        world.servos_on = false;
    }

private:
    FakeClock& clock_;
    Act act_ = Act::move;
    bool running_ = false;
    double t0_ = 0, trial_s_ = 0, T_s_ = 1;
};

// Records every status the supervisor publishes and every event it journals.
struct RecordingObserver : SessionObserver {
    std::vector<SessionStatus> statuses;
    std::vector<JournalEvent> events;
    void status_changed(const SessionStatus& s) override { statuses.push_back(s); }
    void event(const JournalEvent& e) override { events.push_back(e); }
};

}  // namespace gl::trainer::test
