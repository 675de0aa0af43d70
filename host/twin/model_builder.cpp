#include "twin/model_builder.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gl::twin {
namespace {

constexpr double kMm = 0.001;  // the model is in metres, the options in millimetres
constexpr double kG = 0.001;   // ... kilograms, the options in grams

// MG90S case (Tower Pro drawing): 22.8 x 12.2 x 28.5 mm without the tabs.
constexpr double kServoBox[3] = {22.8, 12.2, 28.5};
// VEX 393 case: 40.6 x 49.8 x 24.9 mm.
constexpr double kBackServoBox[3] = {40.6, 49.8, 24.9};
// Electronics (ATmega328P board + INA219 breakout) as one box.
constexpr double kElectronicsBox[3] = {45.0, 30.0, 10.0};

// Collision classes: robot geoms collide with the floor (and the walls) only, never with each
// other. The model lists exactly those pairs (collision_pairs) and MuJoCo checks only them.
const char* kRobotContact = "contype=\"2\" conaffinity=\"1\"";
const char* kFloorContact = "contype=\"1\" conaffinity=\"2\"";

struct Friction {
    double sliding, torsional, rolling;
};
constexpr Friction kGeomDefaultFriction = {1, 0.005, 0.0001};  // MuJoCo's, for geoms that set none
constexpr Friction kWallFriction = {0.3, 0.005, 0.0001};

struct CollisionGeom {
    std::string name;
    Friction friction;
    int condim;
};

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("twin model: " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

void validate(const TwinOptions& o) {
    const auto& g = o.robot.leg;
    require(positive(g.axis_separation_mm), "robot.leg.axis_separation_mm must be > 0");
    require(positive(g.crank_mm), "robot.leg.crank_mm must be > 0");
    require(positive(g.distal_mm), "robot.leg.distal_mm must be > 0");
    require(std::isfinite(o.robot.path.stance_height_mm) && std::isfinite(o.robot.path.x_offset_mm),
            "robot.path stance_height_mm / x_offset_mm must be finite");
    require(std::isfinite(o.payload_g) && o.payload_g >= 0.0, "payload_g must be >= 0");
    require(positive(o.timestep_s) && o.timestep_s <= 0.01, "timestep_s must be in (0, 0.01]");
    require(std::isfinite(o.variation) && o.variation >= 0.0 && o.variation < 0.5, "variation must be in [0, 0.5)");
    const auto& b = o.body;
    require(positive(b.half_length_mm) && positive(b.width_mm) && positive(b.plate_thickness_mm),
            "body half_length_mm / width_mm / plate_thickness_mm must be > 0");
    require(positive(b.perspex_density_kg_m3), "body.perspex_density_kg_m3 must be > 0");
    require(positive(b.link_width_mm) && positive(b.foot_radius_mm), "body link_width_mm / foot_radius_mm must be > 0");
    require(positive(o.contact.sliding), "contact.sliding must be > 0");
    require(o.contact.solref_time_s >= 2.0 * o.timestep_s, "contact.solref_time_s must be >= 2 * timestep_s");
    require(positive(o.shaft.stiffness_nm_per_rad), "shaft.stiffness_nm_per_rad must be > 0");
    if (o.walls.enabled)
        require(positive(o.walls.length_mm) && positive(o.walls.width_mm), "walls.length_mm and width_mm must be > 0");
    for (const ServoSpec* s : {&o.leg_servo, &o.back_servo}) {
        require(positive(s->stall_torque_nm) && positive(s->no_load_speed_rad_s) && positive(s->kp_nm_per_rad) &&
                    positive(s->armature_kg_m2) && positive(s->mass_g),
                std::string("servo spec ") + (s->name ? s->name : "?") +
                    ": stall torque, speed, kp, armature and mass must be > 0");
    }
}

double plate_mass_g(const TwinOptions& o) {
    const auto& b = o.body;
    return b.perspex_density_kg_m3 * (b.half_length_mm * b.width_mm * b.plate_thickness_mm) * 1e-9 / kG;
}

double link_mass_g(const TwinOptions& o, double length_mm) {
    const auto& b = o.body;
    return b.perspex_density_kg_m3 * (length_mm * b.link_width_mm * b.plate_thickness_mm) * 1e-9 / kG;
}

double wrap_pi(double a) { return std::remainder(a, 2.0 * M_PI); }

std::string num(double v) {
    std::ostringstream t;
    t << std::setprecision(9) << v;
    return t.str();
}
// A position given in millimetres, written in metres.
std::string mm3(double x, double y, double z) { return num(x * kMm) + " " + num(y * kMm) + " " + num(z * kMm); }
// Box half-sizes from full millimetre sizes.
std::string half_box(const double s[3]) { return mm3(s[0] / 2, s[1] / 2, s[2] / 2); }
std::string kg(double grams) { return num(grams * kG); }

// The robot's collision geoms (kRobotContact) and the static ones they meet (kFloorContact),
// with the friction and condim each is written with.
std::vector<CollisionGeom> robot_collision_geoms(const TwinOptions& o) {
    const Friction foot = {o.contact.sliding, o.contact.torsional, o.contact.rolling};
    std::vector<CollisionGeom> g = {{"front_plate", kGeomDefaultFriction, 3},
                                    {"rear_plate", kGeomDefaultFriction, 3},
                                    {"back_servo", kGeomDefaultFriction, 3}};
    for (int leg = 0; leg < 4; ++leg) {
        const std::string n = kLegNames[leg];
        g.push_back({"servo_" + n + "_front", kGeomDefaultFriction, 3});
        g.push_back({"servo_" + n + "_rear", kGeomDefaultFriction, 3});
        g.push_back({"foot_" + n + "_geom", foot, 3});
    }
    return g;
}
std::vector<CollisionGeom> static_collision_geoms(const TwinOptions& o) {
    std::vector<CollisionGeom> g = {{"floor", {o.contact.sliding, o.contact.torsional, o.contact.rolling}, 3}};
    if (o.walls.enabled)
        for (const char* w : {"wall_x0", "wall_x1", "wall_y0", "wall_y1"}) g.push_back({w, kWallFriction, 3});
    return g;
}

// Every robot geom against every static geom, with the contact parameters MuJoCo would mix for
// the pair from the two geoms (condim and each friction coefficient: the larger; solref and
// solimp: both geoms have the defaults'). Listed pairs spare MuJoCo the broad phase over the
// robot's 22 bodies, about 15 % of a physics step.
void write_collision_pairs(std::ostringstream& x, const TwinOptions& o) {
    x << "  <contact>\n";
    for (const auto& s : static_collision_geoms(o))
        for (const auto& r : robot_collision_geoms(o)) {
            const double slide = std::max(s.friction.sliding, r.friction.sliding);
            const double spin = std::max(s.friction.torsional, r.friction.torsional);
            const double roll = std::max(s.friction.rolling, r.friction.rolling);
            x << "    <pair geom1=\"" << s.name << "\" geom2=\"" << r.name << "\" condim=\""
              << std::max(s.condim, r.condim) << "\" friction=\"" << num(slide) << " " << num(slide) << " " << num(spin)
              << " " << num(roll) << " " << num(roll) << "\" solref=\"" << num(o.contact.solref_time_s) << " 1\"/>\n";
        }
    x << "  </contact>\n";
}

// Hinge about -y in the body frame: a positive angle turns +x towards +z, i.e. counter-clockwise
// in the leg frame (x forward, y up), exactly as spec §2 measures motor angles.
const char* kLegAxis = "0 -1 0";

void write_chain(std::ostringstream& x, const TwinOptions& o, const std::string& leg, bool front_chain,
                 const FiveBarPose& ref) {
    const auto& g = o.robot.leg;
    const auto& sv = o.leg_servo;
    const std::string side = front_chain ? "front" : "rear";
    const double mx = (front_chain ? 0.5 : -0.5) * g.axis_separation_mm;
    const double theta = front_chain ? ref.theta_front : ref.theta_rear;
    const double knee = wrap_pi((front_chain ? ref.phi_front : ref.phi_rear) - theta);
    const double r = 0.5 * o.body.link_width_mm;
    // The knee keeps its side: crossing 0 or pi would flip the loop into the other branch
    // (the real leg's links hit each other first).
    const double lo = knee > 0 ? 0.03 : -(M_PI - 0.03), hi = knee > 0 ? M_PI - 0.03 : -0.03;

    x << "          <body name=\"crank_" << leg << "_" << side << "\" pos=\"" << mm3(mx, 0, 0) << "\" axisangle=\""
      << kLegAxis << " " << num(theta) << "\">\n"
      << "            <joint name=\"motor_" << leg << "_" << side << "\" type=\"hinge\" axis=\"" << kLegAxis
      << "\" ref=\"" << num(theta) << "\" armature=\"" << num(sv.armature_kg_m2) << "\" frictionloss=\""
      << num(sv.friction_nm) << "\"/>\n"
      << "            <geom name=\"crank_" << leg << "_" << side << "_geom\" type=\"capsule\" size=\"" << num(r * kMm)
      << "\" fromto=\"0 0 0 " << mm3(g.crank_mm, 0, 0) << "\" mass=\"" << kg(link_mass_g(o, g.crank_mm)) << "\"/>\n"
      << "            <body name=\"distal_" << leg << "_" << side << "\" pos=\"" << mm3(g.crank_mm, 0, 0)
      << "\" axisangle=\"" << kLegAxis << " " << num(knee) << "\">\n"
      << "              <joint name=\"knee_" << leg << "_" << side << "\" type=\"hinge\" axis=\"" << kLegAxis
      << "\" ref=\"" << num(knee) << "\" limited=\"true\" range=\"" << num(lo) << " " << num(hi)
      << "\" damping=\"0.0002\" armature=\"1e-6\"/>\n"
      << "              <geom name=\"distal_" << leg << "_" << side << "_geom\" type=\"capsule\" size=\""
      << num(r * kMm) << "\" fromto=\"0 0 0 " << mm3(g.distal_mm, 0, 0) << "\" mass=\""
      << kg(link_mass_g(o, g.distal_mm)) << "\"/>\n";
    if (front_chain) {
        x << "              <geom name=\"foot_" << leg << "_geom\" type=\"sphere\" size=\""
          << num(o.body.foot_radius_mm * kMm) << "\" pos=\"" << mm3(g.distal_mm, 0, 0) << "\" mass=\""
          << kg(o.mass.foot_g) << "\" " << kRobotContact << " condim=\"3\" friction=\"" << num(o.contact.sliding) << " "
          << num(o.contact.torsional) << " " << num(o.contact.rolling) << "\"/>\n"
          << "              <site name=\"foot_" << leg << "\" pos=\"" << mm3(g.distal_mm, 0, 0) << "\"/>\n";
    } else {
        x << "              <site name=\"tip_" << leg << "_rear\" pos=\"" << mm3(g.distal_mm, 0, 0) << "\"/>\n";
    }
    x << "            </body>\n"
      << "          </body>\n";
}

void write_leg(std::ostringstream& x, const TwinOptions& o, int leg, const FiveBarPose& ref) {
    const auto& b = o.body;
    const std::string name = kLegNames[leg];
    const double lx = leg_is_front(leg) ? b.leg_x_mm : -b.leg_x_mm;
    const double ly = leg_is_left(leg) ? b.leg_y_mm : -b.leg_y_mm;
    const double inward = leg_is_left(leg) ? -1.0 : 1.0;  // towards the centre line
    const char* shaft_axis = o.shaft.axis == ShaftAxis::lateral ? kLegAxis : "1 0 0";
    const double s = o.robot.leg.axis_separation_mm;

    x << "        <body name=\"leg_" << name << "\" pos=\"" << mm3(lx, ly, b.leg_z_mm) << "\">\n"
      << "          <joint name=\"shaft_" << name << "\" type=\"hinge\" axis=\"" << shaft_axis << "\" stiffness=\""
      << num(o.shaft.stiffness_nm_per_rad) << "\" damping=\"" << num(o.shaft.damping_nm_s_per_rad)
      << "\" limited=\"true\" range=\"-0.5 0.5\"/>\n";
    // The two servos of the leg sit between the leg plane and the plate edge.
    for (double sx : {0.5 * s, -0.5 * s})
        x << "          <geom name=\"servo_" << name << (sx > 0 ? "_front" : "_rear") << "\" type=\"box\" size=\""
          << half_box(kServoBox) << "\" pos=\"" << mm3(sx, inward * (kServoBox[1] / 2 + 1.0), 0) << "\" mass=\""
          << kg(o.leg_servo.mass_g) << "\" " << kRobotContact << "/>\n";
    x << "          <geom type=\"box\" size=\"" << mm3(s / 2 + kServoBox[0] / 2, 1.0, 6.0) << "\" pos=\""
      << mm3(0, inward * (kServoBox[1] + 3.0), kServoBox[2] / 2) << "\" mass=\"" << kg(o.mass.leg_bracket_g)
      << "\"/>\n";
    write_chain(x, o, name, true, ref);
    write_chain(x, o, name, false, ref);
    x << "        </body>\n";
}

}  // namespace

FiveBarPose reference_leg_pose(const TwinOptions& o) {
    const auto& p = o.robot.path;
    auto pose = five_bar_pose_from_foot(o.robot.leg, p.x_offset_mm, -p.stance_height_mm);
    require(pose.has_value(), "robot.path standing foot (x_offset_mm, -stance_height_mm) = (" + num(p.x_offset_mm) +
                                  ", " + num(-p.stance_height_mm) + ") mm is out of reach of the five-bar leg");
    return *pose;
}

double robot_mass_g(const TwinOptions& o) {
    const auto& g = o.robot.leg;
    const double leg = 2 * o.leg_servo.mass_g + o.mass.leg_bracket_g + o.mass.foot_g + 2 * link_mass_g(o, g.crank_mm) +
                       2 * link_mass_g(o, g.distal_mm);
    return 2 * plate_mass_g(o) + o.back_servo.mass_g + o.mass.electronics_g + o.mass.led_g + 4 * leg + o.payload_g;
}

std::string build_mjcf(const TwinOptions& o) {
    validate(o);
    const FiveBarPose ref = reference_leg_pose(o);
    const auto& b = o.body;
    const double top = b.plate_thickness_mm / 2;  // plate top above the body frame origin
    // Start high enough for any pose; Twin::reset_pose puts the robot on the floor.
    const double z0 = 0.2 / kMm;

    std::ostringstream x;
    x << std::setprecision(9);
    // Semi-implicit Euler: MuJoCo integrates the joint damping implicitly with it, and that is
    // the model's only velocity-dependent force (the servo torques are computed by Twin from
    // the state of each step and written as ctrl). The "implicit" integrator would add the
    // derivatives of the Coriolis and centrifugal forces, about half the cost of a step at this
    // size, for forces that are small at the robot's joint speeds (docs/twin.md).
    x << "<!-- Generated by gl::twin::build_mjcf (host/twin/model_builder.cpp). Do not edit: every number\n"
         "     comes from TwinOptions and is documented in docs/twin.md. Units: m, kg, s, rad. -->\n"
      << "<mujoco model=\"gaitlab_quadruped\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
      << "  <option timestep=\"" << num(o.timestep_s) << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\" "
      << "iterations=\"50\" tolerance=\"1e-10\" collision=\"predefined\"/>\n"
      << "  <default>\n"
      << "    <geom contype=\"0\" conaffinity=\"0\" solref=\"" << num(o.contact.solref_time_s) << " 1\"/>\n"
      << "    <equality solref=\"" << num(2 * o.timestep_s) << " 1\" solimp=\"0.99 0.999 0.0001\"/>\n"
      << "  </default>\n"
      << "  <worldbody>\n"
      << "    <!-- the 600 x 400 mm fabric-covered arena; the plane is infinite for collisions -->\n"
      << "    <geom name=\"floor\" type=\"plane\" pos=\"0.3 0.2 0\" size=\"0.3 0.2 0.01\" " << kFloorContact
      << " condim=\"3\" friction=\"" << num(o.contact.sliding) << " " << num(o.contact.torsional) << " "
      << num(o.contact.rolling) << "\"/>\n";
    if (o.walls.enabled) {
        // Planes on the border facing inwards (a plane is a half-space for collisions), same
        // contact class as the floor. Against a robot inside the arena they act as tall boxes
        // outside the border; unlike boxes, whose bounding spheres span most of the arena, they
        // cost MuJoCo a distance test per robot geom while the robot is away from them.
        const auto& w = o.walls;
        const double L = w.length_mm, W = w.width_mm, h = 75;  // h: half the drawn height
        const double px[4] = {0, L, L / 2, L / 2}, py[4] = {W / 2, W / 2, 0, W};
        const char* normal[4] = {"1 0 0", "-1 0 0", "0 1 0", "0 -1 0"};
        const double half_len[4] = {W / 2, W / 2, L / 2, L / 2};
        const char* names[4] = {"wall_x0", "wall_x1", "wall_y0", "wall_y1"};
        for (int i = 0; i < 4; ++i)
            x << "    <geom name=\"" << names[i] << "\" type=\"plane\" pos=\"" << mm3(px[i], py[i], h) << "\" zaxis=\""
              << normal[i] << "\" size=\"" << mm3(half_len[i], h, 10) << "\" " << kFloorContact
              << " condim=\"3\" friction=\"0.3 0.005 0.0001\"/>\n";
    }
    x << "    <body name=\"front_half\" pos=\"" << mm3(100, 200, z0) << "\">\n";
    if (!o.fixed_base) x << "      <freejoint name=\"root\"/>\n";
    x << "      <geom name=\"front_plate\" type=\"box\" size=\"" << mm3(b.half_length_mm / 2, b.width_mm / 2, top)
      << "\" pos=\"" << mm3(b.half_length_mm / 2, 0, 0) << "\" mass=\"" << kg(plate_mass_g(o)) << "\" " << kRobotContact
      << "/>\n"
      << "      <geom name=\"electronics\" type=\"box\" size=\"" << half_box(kElectronicsBox) << "\" pos=\""
      << mm3(b.half_length_mm / 2, 0, top + kElectronicsBox[2] / 2) << "\" mass=\"" << kg(o.mass.electronics_g)
      << "\"/>\n"
      << "      <geom name=\"led_geom\" type=\"sphere\" size=\"0.0025\" pos=\"" << mm3(0, 0, top + b.led_height_mm)
      << "\" mass=\"" << kg(o.mass.led_g) << "\"/>\n"
      << "      <site name=\"led\" pos=\"" << mm3(0, 0, top + b.led_height_mm) << "\"/>\n";
    if (o.payload_g > 0)
        x << "      <geom name=\"payload_front\" type=\"box\" size=\"0.015 0.015 0.005\" pos=\"" << mm3(25, 0, top + 5)
          << "\" mass=\"" << kg(o.payload_g / 2) << "\"/>\n";
    for (int leg : {1, 3}) write_leg(x, o, leg, ref);

    // Positive back angle: pitch = hollow (about +y the rear half's far end rises, the hinge is
    // the low point); yaw = about +z, the rear end swings to the robot's left.
    const char* back_axis = o.back_axis == BackAxis::pitch ? "0 1 0" : "0 0 1";
    x << "      <body name=\"rear_half\" pos=\"0 0 0\">\n"
      << "        <joint name=\"back\" type=\"hinge\" axis=\"" << back_axis << "\" armature=\""
      << num(o.back_servo.armature_kg_m2) << "\" frictionloss=\"" << num(o.back_servo.friction_nm)
      << "\" limited=\"true\" range=\"-1.2 1.2\"/>\n"
      << "        <geom name=\"rear_plate\" type=\"box\" size=\"" << mm3(b.half_length_mm / 2, b.width_mm / 2, top)
      << "\" pos=\"" << mm3(-b.half_length_mm / 2, 0, 0) << "\" mass=\"" << kg(plate_mass_g(o)) << "\" "
      << kRobotContact << "/>\n"
      << "        <geom name=\"back_servo\" type=\"box\" size=\"" << half_box(kBackServoBox) << "\" pos=\""
      << mm3(-kBackServoBox[0] / 2 - 2, 0, top + kBackServoBox[2] / 2) << "\" mass=\"" << kg(o.back_servo.mass_g)
      << "\" " << kRobotContact << "/>\n";
    if (o.payload_g > 0)
        x << "        <geom name=\"payload_rear\" type=\"box\" size=\"0.015 0.015 0.005\" pos=\""
          << mm3(-25, 0, top + kBackServoBox[2] + 5) << "\" mass=\"" << kg(o.payload_g / 2) << "\"/>\n";
    for (int leg : {0, 2}) write_leg(x, o, leg, ref);
    x << "      </body>\n"
      << "    </body>\n"
      << "  </worldbody>\n";
    write_collision_pairs(x, o);
    x << "  <equality>\n";
    // Five-bar closure: the rear distal tip is pinned to the front distal tip (the foot).
    for (int leg = 0; leg < 4; ++leg) {
        const std::string n = kLegNames[leg];
        x << "    <connect name=\"closure_" << n << "\" body1=\"distal_" << n << "_front\" body2=\"distal_" << n
          << "_rear\" anchor=\"" << mm3(o.robot.leg.distal_mm, 0, 0) << "\"/>\n";
    }
    x << "  </equality>\n"
      << "  <actuator>\n";
    // Torque motors; Twin computes the servo torque (servo_model.h) and writes it as ctrl.
    for (int ch = 0; ch < 9; ++ch) {
        const bool back = ch == 8;
        const std::string joint =
            back ? std::string("back") : "motor_" + std::string(kLegNames[ch / 2]) + (ch % 2 ? "_rear" : "_front");
        const double lim = back ? o.back_servo.stall_torque_nm : o.leg_servo.stall_torque_nm;
        x << "    <motor name=\"servo" << ch << "\" joint=\"" << joint << "\" gear=\"1\" ctrllimited=\"true\" "
          << "ctrlrange=\"" << num(-lim) << " " << num(lim) << "\"/>\n";
    }
    x << "  </actuator>\n"
      << "</mujoco>\n";
    return x.str();
}

}  // namespace gl::twin
