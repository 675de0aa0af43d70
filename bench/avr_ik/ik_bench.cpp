// ATmega328P cycle/accuracy bench for the firmware core's IK (FiveBarSolverQ::ik, the integer
// interface the firmware calls: Q8 mm in, Q16 rad out), the float gait_pose (4 legs + back; the
// host's), the firmware's validate_gait on the paper's active gait (spec §3) and the tick's
// integer pose.
// Build and run on simavr with ./run.sh (avr-g++ builds this + the core sources, g++ builds the
// libsimavr runner runner.cpp, which drives the jobs through the mailbox and checks accuracy
// against a double-precision IK). Not part of the CMake build.
//
// Protocol with the runner: GPIOR0 = 3 asks for a job (the runner fills g_box during that I/O
// write), 1/2 mark the start/end of the timed call (the runner stamps simavr's cycle counter on
// each write), 4 says the results are in g_box. cmd 0 ends the run (sleep with interrupts off).
#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>

#include "core/defaults.h"
#include "core/five_bar_ik.h"
#include "core/gait_validation.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "core/wire_convert.h"

struct Box {
    uint8_t cmd;     // 0 quit, 1 ik, 2 gait_pose, 3 validate_gait, 4 empty (overhead),
                     // 5 the firmware tick's integer pose (4 legs + back -> 9 pulses)
    uint8_t status;  // IkStatus / ParamCheck.ok
    int8_t dir;
    uint8_t param;
    float in[2];
    float out[9];
};
volatile Box g_box __attribute__((used));

int main() {
    cli();
    gl::RobotConfig cfg = gl::default_robot_config();
    const gl::Gait paper_active{
        790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f}, {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
    float ang[9] = {0};
    gl::FirmwareConfig fw;
    gl::default_firmware_config(fw);
    const gl::FiveBarGeometryQ leg_q = gl::leg_geometry(fw.geometry);
    gl::FiveBarSolverQ ik;  // one solver for every job, as the firmware keeps one for its geometry
    const gl::proto::GaitWire gait_w = gl::gait_to_wire(paper_active);
    gl::MotionPlanQ plan;
    gl::prepare_motion_q(gait_w, fw.geometry, plan);
    gl::ServoMapQ maps[9];
    for (uint8_t ch = 0; ch < 9; ++ch) maps[ch] = gl::prepare_servo_map(fw.servo[ch]);
    uint16_t us[9] = {0};
    for (;;) {
        GPIOR0 = 3;
        const uint8_t cmd = g_box.cmd;
        if (cmd == 0) break;
        const float a = g_box.in[0], b = g_box.in[1];
        const int8_t dir = g_box.dir;
        uint8_t status = 0, param = 0;
        if (cmd == 1) {
            // The runner's targets are on the 1/256 mm grid (whole or fractional mm steps of it).
            const int32_t xq = static_cast<int32_t>(a * 256.0f + (a < 0 ? -0.5f : 0.5f));
            const int32_t yq = static_cast<int32_t>(b * 256.0f + (b < 0 ? -0.5f : 0.5f));
            int32_t xs = xq, ys = yq;
            __asm__ volatile("" : "+r"(xs), "+r"(ys));  // converted before the timed call starts
            int32_t tf = 0, tr = 0;
            GPIOR0 = 1;
            status = static_cast<uint8_t>(ik.ik(leg_q, xs, ys, tf, tr));
            GPIOR0 = 2;
            g_box.out[0] = static_cast<float>(tf) / 65536.0f;
            g_box.out[1] = static_cast<float>(tr) / 65536.0f;
        } else if (cmd == 2) {
            GPIOR0 = 1;
            status = static_cast<uint8_t>(gl::gait_pose(paper_active, cfg, a, dir, ang));
            GPIOR0 = 2;
            for (uint8_t i = 0; i < 9; ++i) g_box.out[i] = ang[i];
        } else if (cmd == 3) {
            GPIOR0 = 1;
            const gl::ParamCheck pc = gl::validate_gait(gait_w, fw.geometry, ik);
            GPIOR0 = 2;
            status = pc.ok;
            param = pc.param_index;
        } else if (cmd == 5) {
            const uint32_t t_us = static_cast<uint32_t>(a);
            GPIOR0 = 1;
            uint16_t done = 0;
            const uint16_t cyc = gl::cycle_q16(plan.gait, t_us, done);
            for (uint8_t leg = 0; leg < 4; ++leg) {
                int32_t q[2];
                const gl::IkStatus st = gl::leg_pose_q(plan, ik, leg_q, leg, cyc, dir, q[0], q[1]);
                if (st != gl::IkStatus::ok) status = static_cast<uint8_t>(st);
                for (uint8_t j = 0; j < 2; ++j) {
                    const uint8_t ch = static_cast<uint8_t>(2 * leg + j);
                    us[ch] = gl::angle_q16_to_pulse_us(fw.servo[ch], maps[ch], q[j]);
                }
            }
            us[8] = gl::angle_q16_to_pulse_us(fw.servo[8], maps[8], gl::back_pose_q(plan, cyc));
            GPIOR0 = 2;
            for (uint8_t i = 0; i < 9; ++i) g_box.out[i] = us[i];
        } else {
            GPIOR0 = 1;
            GPIOR0 = 2;
        }
        g_box.status = status;
        g_box.param = param;
        GPIOR0 = 4;
    }
    sleep_enable();
    sleep_cpu();
    for (;;) {
    }
}
