#include "twin/twin.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "twin/model_builder.h"
#include "twin/pulse_map.h"

namespace gl::twin {
namespace {

constexpr int kChannels = 9;
constexpr double kFallTiltCos = 0.6427876;  // cos(50 deg)

mjModel* load_model(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "gaitlab_quadruped.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
        throw std::runtime_error("twin: cannot create the MuJoCo virtual file for the model");
    const int idx = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
    char err[1000] = "";
    mjModel* m = mj_loadXML(name, vfs.get(), err, sizeof err);
    mj_deleteVFS(vfs.get());
    if (!m) throw std::runtime_error(std::string("twin: MuJoCo rejected the generated model: ") + err);
    return m;
}

int id_of(const mjModel* m, mjtObj type, const std::string& name) {
    const int id = mj_name2id(m, type, name.c_str());
    if (id < 0) throw std::logic_error("twin: model has no object named " + name);
    return id;
}

}  // namespace

struct Twin::Impl {
    TwinOptions opt;
    std::string xml;
    FiveBarPose ref{};
    mjModel* m = nullptr;
    mjData* d = nullptr;

    // Per channel.
    std::array<int, kChannels> qadr{}, dadr{};
    std::array<uint16_t, kChannels> pulse{};  // 0 = limp
    std::array<double, kChannels> target{}, half_db{}, torque{}, current{};
    std::array<ServoSpec, kChannels> spec{};
    // Per leg.
    std::array<int, 4> foot_site{}, tip_site{}, foot_geom{}, leg_body{}, shaft_q{};
    std::array<std::array<int, 2>, 4> knee_q{};
    int led_site = -1, front_body = -1, rear_body = -1, floor_geom = -1, root_q = -1;

    double energy_j = 0, charge_mas = 0;
    double t_goal = 0;  // time step() has been asked to reach
    int bad_qacc_seen = 0;

    BatteryPack battery{BatterySpec{}};
    std::array<bool, kChannels> jammed{};
    std::array<double, kChannels> jam_q{};  // the angle a jammed joint is held at
    // A push under way: force (N, world x/y) on each body half until push_until (physics time).
    double push_fx = 0, push_fy = 0, push_until = -1;

    ~Impl() {
        if (d) mj_deleteData(d);
        if (m) mj_deleteModel(m);
    }

    double total_current_ma() const {
        double s = 0;
        for (double c : current) s += c;
        return s;
    }
    // The source behind the tether: the battery's terminal voltage, or the ideal supply.
    double source_v() const {
        if (!battery.enabled()) return opt.supply.voltage_v;
        return battery.terminal_v(total_current_ma() + opt.battery.board_ma);
    }
    double bus_v() const {
        return source_v() - (opt.supply.source_resistance_ohm + opt.supply.shunt_ohm) * total_current_ma() * 1e-3;
    }

    void apply_push() {
        if (root_q < 0) return;
        mju_zero(d->qfrc_applied, m->nv);
        if (d->time >= push_until) return;
        const double force[3] = {push_fx, push_fy, 0}, no_torque[3] = {0, 0, 0};
        const double* led = d->site_xpos + 3 * led_site;
        for (int body : {front_body, rear_body}) {
            // At the LED's height, above the half's own centre of mass.
            const double* c = d->xipos + 3 * body;
            double point[3] = {c[0], c[1], led[2]};
            mj_applyFT(m, d, force, no_torque, point, body, d->qfrc_applied);
        }
    }

    void apply_variation() {
        if (opt.variation <= 0) return;
        std::mt19937 rng(opt.seed);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int leg = 0; leg < 4; ++leg) m->geom_friction[3 * foot_geom[leg]] *= 1.0 + opt.variation * u(rng);
        for (auto& s : spec) s.kp_nm_per_rad *= 1.0 + opt.variation * u(rng);
    }

    void update_drive() {
        for (int ch = 0; ch < kChannels; ++ch) {
            const ServoDrive dr =
                servo_drive(spec[ch], target[ch], d->qpos[qadr[ch]], d->qvel[dadr[ch]], half_db[ch], pulse[ch] == 0);
            torque[ch] = dr.torque_nm;
            current[ch] = dr.current_ma;
            d->ctrl[ch] = dr.torque_nm;
        }
    }

    // A seized gear train: the joint is put back at its angle, at rest, before every step (one
    // step's motion under the loads is all it can make, and that is undone at the next).
    void hold_jammed() {
        for (int ch = 0; ch < kChannels; ++ch) {
            if (!jammed[ch]) continue;
            d->qpos[qadr[ch]] = jam_q[ch];
            d->qvel[dadr[ch]] = 0;
        }
    }

    void physics_step() {
        hold_jammed();
        update_drive();
        if (push_until >= 0) {
            apply_push();
            if (d->time >= push_until) push_until = -1;
        }
        mj_step(m, d);
        const double i_ma = total_current_ma();
        energy_j += bus_v() * i_ma * 1e-3 * m->opt.timestep;
        charge_mas += i_ma * m->opt.timestep;
        battery.draw(i_ma + opt.battery.board_ma, m->opt.timestep);
        if (d->warning[mjWARN_BADQACC].number != bad_qacc_seen)
            throw std::runtime_error(
                "twin: the simulation diverged (MuJoCo bad qacc) at t = " + std::to_string(d->time) + " s");
    }
};

Twin::Twin(const TwinOptions& options) : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    s.opt = options;
    s.xml = build_mjcf(options);
    s.ref = reference_leg_pose(options);
    s.m = load_model(s.xml);
    s.d = mj_makeData(s.m);
    const mjModel* m = s.m;

    for (int ch = 0; ch < kChannels; ++ch) {
        const int act = id_of(m, mjOBJ_ACTUATOR, "servo" + std::to_string(ch));
        const int jnt = m->actuator_trnid[2 * act];
        s.qadr[ch] = m->jnt_qposadr[jnt];
        s.dadr[ch] = m->jnt_dofadr[jnt];
        s.spec[ch] = ch == kBackServo ? options.back_servo : options.leg_servo;
        const auto& cal = options.robot.servo[ch];
        if (!(std::isfinite(cal.us_per_rad) && cal.us_per_rad > 0) || (cal.direction != 1 && cal.direction != -1))
            throw std::invalid_argument("twin: robot.servo[" + std::to_string(ch) +
                                        "] calibration needs us_per_rad > 0 and direction +-1");
        s.half_db[ch] = 0.5 * s.spec[ch].deadband_us / cal.us_per_rad;
        s.target[ch] = s.d->qpos[s.qadr[ch]];
    }
    for (int leg = 0; leg < 4; ++leg) {
        const std::string n = kLegNames[leg];
        s.foot_site[leg] = id_of(m, mjOBJ_SITE, "foot_" + n);
        s.tip_site[leg] = id_of(m, mjOBJ_SITE, "tip_" + n + "_rear");
        s.foot_geom[leg] = id_of(m, mjOBJ_GEOM, "foot_" + n + "_geom");
        s.leg_body[leg] = id_of(m, mjOBJ_BODY, "leg_" + n);
        s.shaft_q[leg] = m->jnt_qposadr[id_of(m, mjOBJ_JOINT, "shaft_" + n)];
        s.knee_q[leg][0] = m->jnt_qposadr[id_of(m, mjOBJ_JOINT, "knee_" + n + "_front")];
        s.knee_q[leg][1] = m->jnt_qposadr[id_of(m, mjOBJ_JOINT, "knee_" + n + "_rear")];
    }
    s.led_site = id_of(m, mjOBJ_SITE, "led");
    s.front_body = id_of(m, mjOBJ_BODY, "front_half");
    s.rear_body = id_of(m, mjOBJ_BODY, "rear_half");
    s.floor_geom = id_of(m, mjOBJ_GEOM, "floor");
    if (!options.fixed_base) s.root_q = m->jnt_qposadr[id_of(m, mjOBJ_JOINT, "root")];
    s.apply_variation();
    s.battery = BatteryPack(options.battery);
    mj_forward(s.m, s.d);
    for (int ch = 0; ch < kChannels; ++ch) s.current[ch] = s.spec[ch].idle_ma;
}

Twin::~Twin() = default;

void Twin::set_servo_pulse(int channel, uint16_t us) {
    if (channel < 0 || channel >= kChannels)
        throw std::out_of_range("twin: servo channel " + std::to_string(channel) + " is not in [0, 8]");
    Impl& s = *impl_;
    s.pulse[channel] = us;
    if (us == 0) return;
    const double clamped = std::clamp<double>(us, s.spec[channel].min_pulse_us, s.spec[channel].max_pulse_us);
    s.target[channel] = pulse_to_angle_rad(s.opt.robot.servo[channel], clamped);
}

void Twin::set_servo_pulses(const uint16_t us[9]) {
    for (int ch = 0; ch < kChannels; ++ch) set_servo_pulse(ch, us[ch]);
}

uint16_t Twin::servo_pulse(int channel) const { return impl_->pulse.at(channel); }

void Twin::step(double dt_s) {
    if (!(std::isfinite(dt_s) && dt_s >= 0))
        throw std::invalid_argument("twin: step(dt) needs a finite dt >= 0, got " + std::to_string(dt_s));
    Impl& s = *impl_;
    s.t_goal += dt_s;
    const double ts = s.m->opt.timestep;
    while (s.d->time + 0.5 * ts <= s.t_goal) s.physics_step();
}

double Twin::time_s() const { return impl_->d->time; }

void Twin::reset_pose(double x_mm, double y_mm, double heading_rad, double settle_s) {
    if (!(std::isfinite(x_mm) && std::isfinite(y_mm) && std::isfinite(heading_rad) && std::isfinite(settle_s) &&
          settle_s >= 0))
        throw std::invalid_argument("twin: reset_pose needs finite x, y, heading and settle_s >= 0");
    Impl& s = *impl_;
    mjModel* m = s.m;
    mjData* d = s.d;
    mj_resetData(m, d);
    const auto& g = s.opt.robot.leg;
    for (int leg = 0; leg < 4; ++leg) {
        const int cf = 2 * leg, cr = 2 * leg + 1;
        std::optional<FiveBarPose> p;
        if (s.pulse[cf] != 0 && s.pulse[cr] != 0) p = five_bar_pose_from_motors(g, s.target[cf], s.target[cr]);
        if (!p) p = s.ref;  // limp leg, or commanded into an impossible pose: the reference
        d->qpos[s.qadr[cf]] = p->theta_front;
        d->qpos[s.qadr[cr]] = p->theta_rear;
        d->qpos[s.knee_q[leg][0]] = std::remainder(p->phi_front - p->theta_front, 2 * M_PI);
        d->qpos[s.knee_q[leg][1]] = std::remainder(p->phi_rear - p->theta_rear, 2 * M_PI);
        d->qpos[s.shaft_q[leg]] = 0;
    }
    d->qpos[s.qadr[kBackServo]] = s.pulse[kBackServo] != 0 ? s.target[kBackServo] : 0.0;

    if (s.root_q >= 0) {
        double* root = d->qpos + s.root_q;
        root[0] = x_mm * 1e-3;
        root[1] = y_mm * 1e-3;
        root[2] = 0.2;
        root[3] = std::cos(heading_rad / 2);
        root[4] = 0;
        root[5] = 0;
        root[6] = std::sin(heading_rad / 2);
        mj_kinematics(m, d);
        double lowest = 1e9;
        for (int leg = 0; leg < 4; ++leg) lowest = std::min(lowest, d->site_xpos[3 * s.foot_site[leg] + 2]);
        root[2] -= lowest - s.opt.body.foot_radius_mm * 1e-3 - 0.0005;  // feet 0.5 mm above the floor
    }
    mj_forward(m, d);
    s.push_until = -1;
    s.t_goal = 0;
    s.bad_qacc_seen = d->warning[mjWARN_BADQACC].number;
    step(settle_s);
    d->time = 0;
    s.t_goal = 0;
    s.energy_j = 0;
    s.charge_mas = 0;
}

LedPose Twin::led_pose() const {
    const Impl& s = *impl_;
    const double* p = s.d->site_xpos + 3 * s.led_site;
    const double* r = s.d->xmat + 9 * s.front_body;
    return {p[0] * 1e3, p[1] * 1e3, p[2] * 1e3, std::atan2(r[3], r[0])};
}

FootPositions Twin::feet() const {
    const Impl& s = *impl_;
    const mjData* d = s.d;
    FootPositions out{};
    for (int leg = 0; leg < 4; ++leg) {
        const double* f = d->site_xpos + 3 * s.foot_site[leg];
        const double* t = d->site_xpos + 3 * s.tip_site[leg];
        const double* bp = d->xpos + 3 * s.leg_body[leg];
        const double* R = d->xmat + 9 * s.leg_body[leg];  // row-major, columns = body axes in world
        double rel[3] = {f[0] - bp[0], f[1] - bp[1], f[2] - bp[2]};
        double local[3];
        for (int i = 0; i < 3; ++i) local[i] = R[i] * rel[0] + R[3 + i] * rel[1] + R[6 + i] * rel[2];
        FootState& fs = out[leg];
        fs.x_mm = f[0] * 1e3;
        fs.y_mm = f[1] * 1e3;
        fs.z_mm = f[2] * 1e3;
        fs.leg_x_mm = local[0] * 1e3;
        fs.leg_y_mm = local[2] * 1e3;  // the leg frame's y is the body's z (up)
        fs.closure_gap_mm =
            std::sqrt((f[0] - t[0]) * (f[0] - t[0]) + (f[1] - t[1]) * (f[1] - t[1]) + (f[2] - t[2]) * (f[2] - t[2])) *
            1e3;
        fs.contact = false;
        for (int c = 0; c < d->ncon; ++c) {
            const mjContact& con = d->contact[c];
            if ((con.geom1 == s.foot_geom[leg] && con.geom2 == s.floor_geom) ||
                (con.geom2 == s.foot_geom[leg] && con.geom1 == s.floor_geom))
                fs.contact = true;
        }
    }
    return out;
}

bool Twin::fallen() const {
    const Impl& s = *impl_;
    // xmat[8] = z component of the body's z axis: cos of its tilt from upright.
    return s.d->xmat[9 * s.front_body + 8] < kFallTiltCos || s.d->xmat[9 * s.rear_body + 8] < kFallTiltCos;
}

double Twin::servo_current_ma(int channel) const { return impl_->current.at(channel); }
double Twin::servo_current_ma() const { return impl_->total_current_ma(); }
double Twin::bus_voltage_v() const { return impl_->bus_v(); }
double Twin::shunt_voltage_mv() const { return impl_->total_current_ma() * impl_->opt.supply.shunt_ohm; }
double Twin::power_mw() const { return impl_->bus_v() * impl_->total_current_ma(); }
double Twin::energy_j() const { return impl_->energy_j; }
double Twin::charge_mas() const { return impl_->charge_mas; }

double Twin::battery_soc() const { return impl_->battery.enabled() ? impl_->battery.soc() : 1.0; }
double Twin::battery_used_mah() const { return impl_->battery.used_mah(); }
double Twin::battery_voltage_v() const { return impl_->source_v(); }
void Twin::swap_battery() { impl_->battery.swap(); }

void Twin::jam_servo(int channel, bool jammed) {
    if (channel < 0 || channel >= kChannels)
        throw std::out_of_range("twin: servo channel " + std::to_string(channel) + " is not in [0, 8]");
    Impl& s = *impl_;
    if (jammed && !s.jammed[channel]) s.jam_q[channel] = s.d->qpos[s.qadr[channel]];
    s.jammed[channel] = jammed;
}

bool Twin::servo_jammed(int channel) const { return impl_->jammed.at(channel); }

void Twin::push(double impulse_ns, double direction_rad, double duration_s) {
    if (!(std::isfinite(impulse_ns) && impulse_ns >= 0 && std::isfinite(direction_rad) && std::isfinite(duration_s) &&
          duration_s > 0))
        throw std::invalid_argument("twin: push needs a finite impulse >= 0, a direction and a duration > 0");
    Impl& s = *impl_;
    if (s.root_q < 0) throw std::logic_error("twin: push needs a free body (fixed_base is set)");
    const double f = impulse_ns / duration_s / 2;  // each half
    s.push_fx = f * std::cos(direction_rad);
    s.push_fy = f * std::sin(direction_rad);
    s.push_until = s.d->time + duration_s;
}

std::array<double, 9> Twin::joint_angles_rad() const {
    std::array<double, 9> a{};
    for (int ch = 0; ch < kChannels; ++ch) a[ch] = impl_->d->qpos[impl_->qadr[ch]];
    return a;
}
std::array<double, 9> Twin::joint_targets_rad() const { return impl_->target; }
std::array<double, 9> Twin::servo_torques_nm() const { return impl_->torque; }

const TwinOptions& Twin::options() const { return impl_->opt; }
const std::string& Twin::mjcf() const { return impl_->xml; }
double Twin::mass_kg() const {
    double total = 0;
    for (int b = 0; b < impl_->m->nbody; ++b) total += impl_->m->body_mass[b];
    return total;
}
const mjModel_* Twin::model() const { return impl_->m; }
const mjData_* Twin::data() const { return impl_->d; }

}  // namespace gl::twin
