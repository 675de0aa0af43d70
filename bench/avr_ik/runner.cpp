// libsimavr runner for ik_bench.cpp (see run.sh): feeds jobs through the firmware's mailbox,
// stamps simavr's cycle counter on the GPIOR0 markers and checks the IK against double precision.
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/defaults.h"
#include "core/motion.h"
#include "core/servo_map.h"
#include "core/wire_convert.h"
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>

namespace {

struct Box {  // must match ik_bench.cpp (AVR: packed, little-endian, 32-bit IEEE float)
    uint8_t cmd, status;
    int8_t dir;
    uint8_t param;
    float in[2];
    float out[9];
};
static_assert(sizeof(Box) == 48, "layout");

struct Job {
    uint8_t cmd;
    float a, b;
    int8_t dir;
};

avr_t* g_avr;
uint16_t g_box_addr;
Job g_job;
uint64_t g_t0, g_t1;
bool g_have_result;
bool g_timing;           // between the start and stop markers
uint64_t* g_prof;        // cycles per flash byte address, when profiling
uint8_t g_prof_cmd = 1;  // which job the profile covers (IK_BENCH_PROFILE_CMD, default the IK)

void on_gpior0(avr_t* avr, avr_io_addr_t addr, uint8_t v, void*) {
    avr->data[addr] = v;
    if (v == 1) {
        g_t0 = avr->cycle;
        g_timing = true;
    } else if (v == 2) {
        g_t1 = avr->cycle;
        g_timing = false;
    } else if (v == 3) {
        Box b;
        memset(&b, 0, sizeof b);
        b.cmd = g_job.cmd;
        b.dir = g_job.dir;
        b.in[0] = g_job.a;
        b.in[1] = g_job.b;
        memcpy(&avr->data[g_box_addr], &b, sizeof b);
    } else if (v == 4) g_have_result = true;
}

// Runs one job to completion; returns the timed cycles (marker to marker).
uint64_t run(const Job& j, Box& out) {
    g_job = j;
    g_have_result = false;
    while (!g_have_result) {
        const uint32_t pc = g_avr->pc;
        const uint64_t c0 = g_avr->cycle;
        const int st = avr_run(g_avr);
        if (g_prof && g_timing && j.cmd == g_prof_cmd && pc < 0x8000) g_prof[pc] += g_avr->cycle - c0;
        if (st == cpu_Done || st == cpu_Crashed) {
            fprintf(stderr, "AVR stopped (state %d)\n", st);
            exit(2);
        }
    }
    memcpy(&out, &g_avr->data[g_box_addr], sizeof out);
    return g_t1 - g_t0;
}

// Double-precision reference of spec §2 with the same rejection rules (default geometry).
const double A = 42.0, B = 68.0, HD = 17.5, MARGIN = 5.0 * M_PI / 180.0;
int ref_ik(double x, double y, double& tf, double& tr) {
    const double spread = 2 * A * B * cos(MARGIN);
    const double min2 = A * A + B * B - spread, max2 = A * A + B * B + spread;
    const double uf[2] = {x - HD, y}, ur[2] = {x + HD, y};
    const double df2 = uf[0] * uf[0] + y * y, dr2 = ur[0] * ur[0] + y * y;
    if (!(df2 >= min2 && df2 <= max2)) return 2;
    if (!(dr2 >= min2 && dr2 <= max2)) return 3;
    double e[2][2];
    const double* us[2] = {uf, ur};
    const double d2s[2] = {df2, dr2};
    for (int k = 0; k < 2; ++k) {
        const double side = k == 0 ? 1.0 : -1.0;
        const double af = 0.5 * (A * A - B * B + d2s[k]) / d2s[k];
        const double h = side * sqrt(fmax(0.0, A * A / d2s[k] - af * af));
        e[k][0] = af * us[k][0] - h * us[k][1];
        e[k][1] = af * us[k][1] + h * us[k][0];
    }
    const double cr = (e[0][0] - uf[0]) * (e[1][1] - y) - (e[0][1] - y) * (e[1][0] - ur[0]);
    if (!(cr >= B * B * sin(MARGIN))) return 4;
    tf = atan2(e[0][1], e[0][0]);
    tr = atan2(e[1][1], e[1][0]);
    return 0;
}

double wrap(double a) {
    while (a > M_PI) a -= 2 * M_PI;
    while (a < -M_PI) a += 2 * M_PI;
    return a;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s ik_bench.elf box_addr_hex [grid_step_mm]\n", argv[0]);
        return 1;
    }
    const double step = argc > 3 ? atof(argv[3]) : 1.0;
    elf_firmware_t f;
    memset(&f, 0, sizeof f);
    if (elf_read_firmware(argv[1], &f)) return 1;
    g_box_addr = static_cast<uint16_t>(strtoul(argv[2], 0, 16) & 0xFFFF);
    g_avr = avr_make_mcu_by_name("atmega328p");
    avr_init(g_avr);
    g_avr->frequency = 16000000;
    g_avr->log = 0;
    avr_load_firmware(g_avr, &f);
    avr_register_io_write(g_avr, 0x3E, on_gpior0, nullptr);  // GPIOR0 (I/O 0x1E)

    // Optional profile of the IK calls: cycles per function, from `avr-nm -n` output.
    const char* syms = getenv("IK_BENCH_PROFILE");
    if (syms) g_prof = static_cast<uint64_t*>(calloc(0x8000, sizeof(uint64_t)));
    if (getenv("IK_BENCH_PROFILE_CMD")) g_prof_cmd = static_cast<uint8_t>(atoi(getenv("IK_BENCH_PROFILE_CMD")));
    Box r;
    const uint64_t overhead = run(Job{4, 0, 0, 0}, r);
    // IK grid: every target in a box around the workspace (rejected ones timed separately).
    uint64_t ok_n = 0, ok_sum = 0, ok_max = 0, ok_min = ~0ull, rej_n = 0, rej_sum = 0, rej_max = 0;
    uint64_t mism = 0;
    double worst = 0, wx = 0, wy = 0, mx = 0, my = 0;
    for (double y = -125.0; y <= 40.0; y += step) {
        for (double x = -80.0; x <= 80.0; x += step) {
            const float xf = static_cast<float>(x), yf = static_cast<float>(y);
            const uint64_t c = run(Job{1, xf, yf, 0}, r) - overhead;
            double tf, tr;
            const int st = ref_ik(xf, yf, tf, tr);
            if (st != r.status) {
                if (mism < 10) printf("status mismatch at (%.2f, %.2f): avr %d double %d\n", x, y, r.status, st);
                ++mism;
            }
            if (r.status == 0) {
                ++ok_n;
                ok_sum += c;
                if (c > ok_max) {
                    ok_max = c;
                    mx = x;
                    my = y;
                }
                ok_min = c < ok_min ? c : ok_min;
                if (st == 0) {
                    const double e = fmax(fabs(wrap(r.out[0] - tf)), fabs(wrap(r.out[1] - tr)));
                    if (e > worst) {
                        worst = e;
                        wx = x;
                        wy = y;
                    }
                }
            } else {
                ++rej_n;
                rej_sum += c;
                rej_max = c > rej_max ? c : rej_max;
            }
        }
    }
    printf("ik ok: %llu calls, cycles mean %.0f min %llu max %llu at (%.2f, %.2f)\n", (unsigned long long)ok_n,
           double(ok_sum) / ok_n, (unsigned long long)ok_min, (unsigned long long)ok_max, mx, my);
    // IK_BENCH_WORST=1: the profile covers only one more run of the slowest accepted target.
    if (g_prof && getenv("IK_BENCH_WORST")) {
        memset(g_prof, 0, 0x8000 * sizeof(uint64_t));
        run(Job{1, static_cast<float>(mx), static_cast<float>(my), 0}, r);
    }
    printf("ik rejected: %llu calls, cycles mean %.0f max %llu\n", (unsigned long long)rej_n,
           rej_n ? double(rej_sum) / rej_n : 0.0, (unsigned long long)rej_max);
    printf("ik max angle error vs double: %.6f deg at (%.2f, %.2f); status mismatches %llu\n", worst * 180 / M_PI, wx,
           wy, (unsigned long long)mism);
    // Control tick: gait_pose over one period of the paper active gait, both directions.
    uint64_t p_sum = 0, p_max = 0, p_n = 0, p_fail = 0;
    for (int dir = -1; dir <= 1; dir += 2)
        for (int t = 0; t < 790; t += 10) {
            const uint64_t c = run(Job{2, float(t), 0, int8_t(dir)}, r) - overhead;
            p_sum += c;
            p_max = c > p_max ? c : p_max;
            ++p_n;
            p_fail += r.status != 0;
        }
    printf("gait_pose: %llu ticks, cycles mean %.0f max %llu (%.2f%% of a 10 ms tick), %llu failed\n",
           (unsigned long long)p_n, double(p_sum) / p_n, (unsigned long long)p_max, 100.0 * p_max / 160000.0,
           (unsigned long long)p_fail);
    {
        // The firmware tick's integer pose (4 legs + back to pulses), and the same code built for
        // the host: every pulse must be identical (the HIL predictor relies on it).
        gl::FirmwareConfig fw;
        gl::default_firmware_config(fw);
        const gl::Gait g{790.0f, {0.58f, 0.13f, 0.13f, 0.20f, 0.08f}, {0.56f, 0.30f, 0.43f, 0.52f, 0.50f}, 35.0f};
        gl::MotionPlanQ plan;
        gl::prepare_motion_q(gl::gait_to_wire(g), fw.geometry, plan);
        gl::FiveBarSolverQ ik;
        uint64_t q_sum = 0, q_max = 0, q_n = 0, q_mism = 0;
        for (int dir = -1; dir <= 1; dir += 2)
            for (uint32_t t = 0; t < 2 * 790000u; t += 2500) {
                const uint64_t c = run(Job{5, float(t), 0, int8_t(dir)}, r) - overhead;
                q_sum += c;
                q_max = c > q_max ? c : q_max;
                ++q_n;
                uint16_t done = 0;
                const uint16_t cyc = gl::cycle_q16(plan.gait, t, done);
                uint16_t us[9];
                for (uint8_t leg = 0; leg < 4; ++leg) {
                    int32_t q[2] = {0, 0};
                    gl::leg_pose_q(plan, ik, gl::leg_geometry(fw.geometry), leg, cyc, int8_t(dir), q[0], q[1]);
                    for (int j = 0; j < 2; ++j)
                        us[2 * leg + j] = gl::angle_q16_to_pulse_us(fw.servo[2 * leg + j],
                                                                    gl::prepare_servo_map(fw.servo[2 * leg + j]), q[j]);
                }
                us[8] = gl::angle_q16_to_pulse_us(fw.servo[8], gl::prepare_servo_map(fw.servo[8]),
                                                  gl::back_pose_q(plan, cyc));
                for (int ch = 0; ch < 9; ++ch)
                    if (float(us[ch]) != r.out[ch]) {
                        if (q_mism < 10)
                            printf("int pose mismatch t=%u dir %d ch %d: avr %.0f host %u\n", t, dir, ch, r.out[ch],
                                   us[ch]);
                        ++q_mism;
                    }
            }
        printf(
            "tick pose (integer, 4 legs + back -> pulses): %llu calls, cycles mean %.0f max %llu; per leg ~%.0f; "
            "AVR vs host pulse mismatches %llu\n",
            (unsigned long long)q_n, double(q_sum) / q_n, (unsigned long long)q_max, double(q_sum) / q_n / 4,
            (unsigned long long)q_mism);
    }
    const uint64_t v = run(Job{3, 0, 0, 0}, r) - overhead;
    if (g_prof) {
        FILE* f = fopen(syms, "r");
        char line[512];
        unsigned long addrs[4096];
        char names[4096][96];
        int n = 0;
        while (f && n < 4096 && fgets(line, sizeof line, f)) {
            char type;
            if (sscanf(line, "%lx %c %95s", &addrs[n], &type, names[n]) == 3 && (type == 'T' || type == 't') &&
                addrs[n] < 0x8000)
                ++n;
        }
        if (f) fclose(f);
        static uint64_t per[4096];
        uint64_t total = 0;
        for (unsigned a = 0; a < 0x8000; ++a) {
            if (!g_prof[a]) continue;
            total += g_prof[a];
            int k = -1;
            for (int i = 0; i < n; ++i)
                if (addrs[i] <= a && (k < 0 || addrs[i] > addrs[k])) k = i;
            if (k >= 0) per[k] += g_prof[a];
        }
        if (const char* dump = getenv("IK_BENCH_PCS_DUMP")) {  // "pc cycles" per instruction
            FILE* d = fopen(dump, "w");
            for (unsigned a = 0; d && a < 0x8000; ++a)
                if (g_prof[a]) fprintf(d, "%x %llu\n", a, (unsigned long long)g_prof[a]);
            if (d) fclose(d);
        }
        if (getenv("IK_BENCH_PCS")) {
            for (int pass = 0; pass < 40; ++pass) {
                unsigned best = 0;
                for (unsigned a = 0; a < 0x8000; ++a)
                    if (g_prof[a] > g_prof[best]) best = a;
                if (!g_prof[best]) break;
                printf("  pc %04x %5.2f%%\n", best, 100.0 * g_prof[best] / total);
                g_prof[best] = 0;
            }
        }
        for (int pass = 0; pass < 15; ++pass) {
            int best = -1;
            for (int i = 0; i < n; ++i)
                if (per[i] && (best < 0 || per[i] > per[best])) best = i;
            if (best < 0) break;
            printf("  profile %5.1f%% %s\n", 100.0 * per[best] / total, names[best]);
            per[best] = 0;
        }
    }
    printf("validate_gait (paper active): %llu cycles = %.1f ms, ok %d param %d\n", (unsigned long long)v, v / 16000.0,
           r.status, r.param);
    return 0;
}
