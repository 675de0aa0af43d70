// ATmega328P cycle/accuracy bench for the firmware core's IK (five_bar_ik), the control-tick pose
// (gait_pose, 4 legs + back) and validate_gait on the paper's active gait (SPEC 3).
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
#ifdef IK_BENCH_INTQ
#include "core/servo_map.h"
#endif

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
    const gl::Gait paper_active{790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f},
                                {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
    float ang[9] = {0};
#ifdef IK_BENCH_INTQ
    gl::MotionPlanQ plan;
    gl::prepare_motion_q(paper_active, cfg, plan);
    gl::ServoMapQ maps[9];
    for (uint8_t ch = 0; ch < 9; ++ch) maps[ch] = gl::prepare_servo_map(cfg.servo[ch]);
    uint16_t us[9] = {0};
#endif
    for (;;) {
        GPIOR0 = 3;
        const uint8_t cmd = g_box.cmd;
        if (cmd == 0) break;
        const float a = g_box.in[0], b = g_box.in[1];
        const int8_t dir = g_box.dir;
        uint8_t status = 0, param = 0;
        if (cmd == 1) {
            float tf = 0.0f, tr = 0.0f;
            GPIOR0 = 1;
            status = static_cast<uint8_t>(gl::five_bar_ik(cfg.leg, a, b, tf, tr));
            GPIOR0 = 2;
            g_box.out[0] = tf;
            g_box.out[1] = tr;
        } else if (cmd == 2) {
            GPIOR0 = 1;
            status = static_cast<uint8_t>(gl::gait_pose(paper_active, cfg, a, dir, ang));
            GPIOR0 = 2;
            for (uint8_t i = 0; i < 9; ++i) g_box.out[i] = ang[i];
        } else if (cmd == 3) {
            GPIOR0 = 1;
            const gl::ParamCheck pc = gl::validate_gait(paper_active, cfg);
            GPIOR0 = 2;
            status = pc.ok;
            param = pc.param_index;
#ifdef IK_BENCH_INTQ
        } else if (cmd == 5) {
            const uint32_t t_us = static_cast<uint32_t>(a);
            GPIOR0 = 1;
            uint16_t done = 0;
            const uint16_t cyc = gl::cycle_q16(plan.gait, t_us, done);
            for (uint8_t leg = 0; leg < 4; ++leg) {
                int32_t q[2];
                const gl::IkStatus st = gl::leg_pose_q(plan, cfg.leg, leg, cyc, dir, q[0], q[1]);
                if (st != gl::IkStatus::ok) status = static_cast<uint8_t>(st);
                for (uint8_t j = 0; j < 2; ++j) {
                    const uint8_t ch = static_cast<uint8_t>(2 * leg + j);
                    us[ch] = gl::angle_q16_to_pulse_us(cfg.servo[ch], maps[ch], q[j]);
                }
            }
            us[8] = gl::angle_q16_to_pulse_us(cfg.servo[8], maps[8], gl::back_pose_q(plan, cyc));
            GPIOR0 = 2;
            for (uint8_t i = 0; i < 9; ++i) g_box.out[i] = us[i];
#endif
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
    for (;;) {}
}
