// LinkTrialRobot (the trainer's robot over the serial link) against the real firmware in
// gaitlab-emu: what its stop() leaves the robot doing.
#include <doctest/doctest.h>

#include "core/defaults.h"
#include "emu_robot.h"
#include "emu_process.h"
#include "protocol/paper_gaits.h"
#include "rig/link_trial_robot.h"

using namespace gl;
using namespace std::chrono_literals;

TEST_CASE("LinkTrialRobot::stop ends a running trial and leaves the robot standing, a held start pose too") {
    rig_test::EmuRobot emu_robot;
    link::Client& client = emu_robot.client;
    rig::LinkTrialRobot& robot = emu_robot.robot;
    const auto state = [&] { return client.status().state; };
    constexpr uint8_t kHolding = static_cast<uint8_t>(proto::DeviceState::holding_pose);

    robot.hold_start_pose(0);
    REQUIRE(state() == kHolding);
    robot.stop();  // the cleanup after a failed trial: nothing runs, the robot keeps standing
    CHECK(state() == kHolding);

    client.set_gait(gl::proto::paper_active_gait_wire());
    robot.start_trial(20, 1);
    REQUIRE(state() == static_cast<uint8_t>(proto::DeviceState::running_trial));
    robot.stop();
    const auto done = client.wait_trial_done(2s);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::stopped_by_host));
    CHECK(state() == kHolding);
}

TEST_CASE("LinkTrialRobot::set_steering is accepted before and during a trial, release() leaves the robot limp") {
    rig_test::EmuRobot emu_robot;
    link::Client& client = emu_robot.client;
    rig::LinkTrialRobot& robot = emu_robot.robot;
    const auto state = [&] { return client.status().state; };
    constexpr uint8_t kIdle = static_cast<uint8_t>(proto::DeviceState::idle);

    // Out of range: refused on the host, with the values in the message.
    CHECK_THROWS_WITH_AS(robot.set_steering(100, -150),
                         "steering 100.000000/-150.000000 %: each side's scale must be within -100..100",
                         std::invalid_argument);
    CHECK_THROWS_AS(robot.set_steering(std::nan(""), 0), std::invalid_argument);
    robot.hold_start_pose(0);
    robot.release();  // a held pose: limp in one call
    CHECK(state() == kIdle);
    robot.release();  // idle: nothing to do, no error
    CHECK(state() == kIdle);

    client.set_gait(gl::proto::paper_active_gait_wire());
    robot.set_steering(99.6, -40.2);  // rounded to whole percents: accepted
    robot.start_trial(20, 1);
    REQUIRE(state() == static_cast<uint8_t>(proto::DeviceState::running_trial));
    robot.set_steering(100, -100);  // during the trial
    robot.release();
    const auto done = client.wait_trial_done(2s);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == static_cast<uint8_t>(proto::EndReason::released));
    CHECK(state() == kIdle);
}
