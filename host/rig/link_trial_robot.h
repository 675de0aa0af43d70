// The trainer's TrialRobot on a real link: a board on a serial port, or gaitlab-emu / the sim
// world on a pseudo-terminal (the same code either way). Measurement failures (link lost,
// board reset, failsafe, low battery, sensor missing, over-current) become TrialFailure or
// TrialOutcome::failure, so the session retries them instead of scoring them.
#pragma once
#include <functional>
#include <string>

#include "core/types.h"
#include "link/client.h"
#include "trainer/robot_interface.h"
#include "trainer/session_clock.h"

namespace gl::rig {

struct LinkTrialRobotOptions {
    uint16_t telemetry_period_ms = 50;
    uint16_t failsafe_ms = 500;
    // The clock the robot settles on: null, the steady clock (a real board); the sim world's
    // virtual clock (rig/sim_clock.h). The client's own timeouts (TRIAL_DONE) are on the
    // client's clock (link::ClientOptions::driver).
    trainer::Clock* clock = nullptr;
    // Client seconds per robot second, for TRIAL_DONE timeouts (1 for a real board and for a
    // lock-step sim world; a free-running sim world is faster, so 1 is a safe bound there too).
    double wall_per_robot_s = 1.0;
    // PING all the time, not only during trials: the sim world's host-silence guard holds its
    // virtual clock back while the host is silent, so a quiet host would slow it down.
    bool keepalive_always = false;
};

class LinkTrialRobot final : public trainer::TrialRobot {
public:
    LinkTrialRobot(link::Client& client, const RobotConfig& robot, LinkTrialRobotOptions opts = {});

    void label(const trainer::TrialLabel& l) override { label_ = l; }
    void hold_start_pose(double settle_s) override;
    void set_gait(const trainer::Genes& g) override;
    void start_trial(int cycles, int direction) override;
    trainer::TrialOutcome wait_trial_done(double timeout_s) override;
    void stop() noexcept override;
    // SET_STEERING, each side rounded to a whole percent; TrialFailure when the link fails or
    // the firmware is older than protocol 1.2.
    void set_steering(double left_pct, double right_pct) override;
    // LIMP (two STOPs on an older firmware).
    void release() noexcept override;

    // Uploads the robot description (geometry + every servo calibration) to the board.
    void upload_robot();

private:
    void ensure_link();
    void keepalive_off();
    std::string telemetry_summary() const;

    link::Client& client_;
    trainer::SteadyClock steady_;
    RobotConfig robot_;
    LinkTrialRobotOptions opts_;
    trainer::TrialLabel label_;
    uint64_t resets_at_start_ = 0;
    uint64_t resets_at_upload_ = 0;  // a board reset loses what was not saved: upload again
    // Telemetry of the running trial.
    struct TelemetryStats {
        uint64_t frames = 0;
        double peak_ma = 0, sum_ma = 0, min_bus_mv = 1e9, sum_bus_mv = 0;
    };
    std::shared_ptr<TelemetryStats> tele_;
};

}  // namespace gl::rig
