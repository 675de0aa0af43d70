// spec §2: the five-bar IK against its FK, the knee branch, and every rejection.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/defaults.h"
#include "core/five_bar_ik.h"

using namespace gl;

namespace {

FiveBarGeometry default_leg() { return default_robot_config().leg; }

// Elbow of motor at (mx, 0) with angle theta.
void elbow_of(const FiveBarGeometry& g, float mx, float theta, double& ex, double& ey) {
    ex = mx + g.crank_mm * std::cos(theta);
    ey = g.crank_mm * std::sin(theta);
}

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// spec §2 in double precision (default leg unless told), with the IK's rejection rules; also
// returns how close the target is to a rejection boundary (squared-distance slack in mm^2, sine
// slack).
struct Reference {
    int status;  // IkStatus as int
    double theta_front, theta_rear;
    double reach_slack, sine_slack;
};

Reference reference_ik(double x, double y, double margin_deg = 5.0, double b = 68.0) {
    const double a = 42.0, h = 17.5, margin = margin_deg * M_PI / 180.0;
    const double spread = 2 * a * b * std::cos(margin);
    const double min2 = a * a + b * b - spread, max2 = a * a + b * b + spread;
    Reference r{0, 0.0, 0.0, 1e9, 1e9};
    const double u[2][2] = {{x - h, y}, {x + h, y}};
    double e[2][2];
    for (int k = 0; k < 2; ++k) {
        const double d2 = u[k][0] * u[k][0] + u[k][1] * u[k][1];
        r.reach_slack = std::min(r.reach_slack, std::min(std::fabs(d2 - min2), std::fabs(d2 - max2)));
        if (!(d2 >= min2 && d2 <= max2)) {
            r.status = k == 0 ? int(IkStatus::out_of_reach_front) : int(IkStatus::out_of_reach_rear);
            return r;
        }
        const double along = 0.5 * (a * a - b * b + d2) / d2;
        const double across = (k == 0 ? 1.0 : -1.0) * std::sqrt(std::max(0.0, a * a / d2 - along * along));
        e[k][0] = along * u[k][0] - across * u[k][1];
        e[k][1] = along * u[k][1] + across * u[k][0];
    }
    const double s = cross(e[0][0] - u[0][0], e[0][1] - u[0][1], e[1][0] - u[1][0], e[1][1] - u[1][1]) / (b * b);
    r.sine_slack = std::fabs(s - std::sin(margin));
    if (!(s >= std::sin(margin))) {
        r.status = int(IkStatus::near_singularity);
        return r;
    }
    r.theta_front = std::atan2(e[0][1], e[0][0]);
    r.theta_rear = std::atan2(e[1][1], e[1][0]);
    return r;
}

}  // namespace

TEST_CASE("IK angles within 2e-4 rad of double precision, statuses agree away from the edges") {
    const FiveBarGeometry g = default_leg();
    double worst = 0.0, worst_x = 0.0, worst_y = 0.0;
    int solved = 0, edge_disagreements = 0;
    // An off-grid sweep (steps that are not multiples of the 1/256 mm grid) over the whole
    // workspace and beyond; the reference gets the target rounded to that grid like the IK.
    for (double y = -126.0; y <= 45.0; y += 0.377) {
        for (double x = -85.0; x <= 85.0; x += 0.413) {
            const double xr = std::round(x * 256.0) / 256.0, yr = std::round(y * 256.0) / 256.0;
            const Reference ref = reference_ik(xr, yr);
            float tf = 0, tr = 0;
            const int st = int(five_bar_ik(g, float(x), float(y), tf, tr));
            if (st != ref.status) {
                // Only where the double decision itself is within rounding of a threshold.
                CAPTURE(x);
                CAPTURE(y);
                CHECK((ref.reach_slack < 0.01 || ref.sine_slack < 1e-4));
                ++edge_disagreements;
                continue;
            }
            if (st != 0) continue;
            ++solved;
            const double e = std::max(std::fabs(std::remainder(tf - ref.theta_front, 2 * M_PI)),
                                      std::fabs(std::remainder(tr - ref.theta_rear, 2 * M_PI)));
            if (e > worst) {
                worst = e;
                worst_x = x;
                worst_y = y;
            }
        }
    }
    MESSAGE(solved << " solved, worst " << worst << " rad (" << worst * 180 / M_PI << " deg) at (" << worst_x << ", "
                   << worst_y << "), " << edge_disagreements << " status disagreements at the edges");
    CHECK(solved > 50000);
    CHECK(worst < 2e-4);
    CHECK(edge_disagreements < 20);
}

TEST_CASE("IK then FK returns the target within 0.01 mm over the reachable grid") {
    const FiveBarGeometry g = default_leg();
    int reachable = 0, total = 0;
    double worst = 0.0;
    for (float y = -110.0f; y <= -20.0f; y += 2.5f) {
        for (float x = -60.0f; x <= 60.0f; x += 2.5f) {
            ++total;
            float tf = 0, tr = 0;
            if (five_bar_ik(g, x, y, tf, tr) != IkStatus::ok) continue;
            ++reachable;
            float fx = 0, fy = 0;
            REQUIRE(five_bar_fk(g, tf, tr, fx, fy));
            worst = std::max(worst, std::hypot(double(fx) - x, double(fy) - y));
        }
    }
    MESSAGE("reachable " << reachable << " of " << total << ", worst round trip " << worst << " mm");
    CHECK(worst < 0.01);
    CHECK(reachable > total / 4);  // a real workspace, not a handful of points
}

TEST_CASE("IK keeps both knees outside") {
    const FiveBarGeometry g = default_leg();
    const float h = 0.5f * g.axis_separation_mm;
    int checked = 0;
    for (float y = -105.0f; y <= -30.0f; y += 5.0f) {
        for (float x = -40.0f; x <= 40.0f; x += 5.0f) {
            float tf = 0, tr = 0;
            if (five_bar_ik(g, x, y, tf, tr) != IkStatus::ok) continue;
            ++checked;
            double efx, efy, erx, ery;
            elbow_of(g, h, tf, efx, efy);
            elbow_of(g, -h, tr, erx, ery);
            // Front elbow counter-clockwise of front motor -> foot (ahead), rear clockwise (behind).
            CHECK(cross(x - h, y, efx - h, efy) > 0.0);
            CHECK(cross(x + h, y, erx + h, ery) < 0.0);
            // The rear elbow is behind the front one.
            CHECK(erx < efx);
        }
    }
    CHECK(checked > 50);
    // The standing pose: elbows splayed outside the motors.
    float tf = 0, tr = 0;
    REQUIRE(five_bar_ik(g, 0.0f, -80.0f, tf, tr) == IkStatus::ok);
    CHECK(h + g.crank_mm * std::cos(tf) > h);
    CHECK(-h + g.crank_mm * std::cos(tr) < -h);
    // Symmetric geometry: the standing angles mirror each other (theta_r = pi - theta_f).
    CHECK(std::cos(tr) == doctest::Approx(-std::cos(tf)).epsilon(1e-5));
    CHECK(std::sin(tr) == doctest::Approx(std::sin(tf)).epsilon(1e-5));
}

TEST_CASE("IK rejects targets outside the workspace, naming the motor") {
    const FiveBarGeometry g = default_leg();
    float tf = 123.0f, tr = 456.0f;
    CHECK(five_bar_ik(g, 0.0f, -120.0f, tf, tr) == IkStatus::out_of_reach_front);
    CHECK(five_bar_ik(g, 60.0f, -80.0f, tf, tr) == IkStatus::out_of_reach_rear);
    CHECK(five_bar_ik(g, -60.0f, -80.0f, tf, tr) == IkStatus::out_of_reach_front);
    // Inside the inner circle |crank - distal| = 26 mm around the front motor.
    CHECK(five_bar_ik(g, 17.5f, -20.0f, tf, tr) == IkStatus::out_of_reach_front);
    // Outputs untouched on rejection.
    CHECK(tf == 123.0f);
    CHECK(tr == 456.0f);
}

TEST_CASE("IK rejects within the margin of the annulus edges (crank and distal collinear)") {
    FiveBarGeometry g = default_leg();
    FiveBarGeometry g0 = g;
    g0.singularity_margin_deg = 0.0f;
    float tf, tr;
    // 5 deg margin: outer radius sqrt(a^2 + b^2 + 2ab cos 5deg) = 109.90 mm, inner 26.42 mm.
    const double outer = std::sqrt(42.0 * 42 + 68.0 * 68 + 2 * 42.0 * 68 * std::cos(5 * M_PI / 180));
    const double inner = std::sqrt(42.0 * 42 + 68.0 * 68 - 2 * 42.0 * 68 * std::cos(5 * M_PI / 180));
    CHECK(outer == doctest::Approx(109.90).epsilon(1e-3));
    // Straight below the front motor, just beyond the shrunk outer edge but inside 110 mm.
    const float just_out = static_cast<float>(outer + 0.03);
    CHECK(five_bar_ik(g, 17.5f, -just_out, tf, tr) == IkStatus::out_of_reach_front);
    CHECK(five_bar_ik(g0, 17.5f, -just_out, tf, tr) != IkStatus::out_of_reach_front);
    const float just_in = static_cast<float>(outer - 0.03);
    CHECK(five_bar_ik(g, 17.5f, -just_in, tf, tr) != IkStatus::out_of_reach_front);
    // Rear: 109.95 mm from the rear motor at -60 deg, where the front distance (97 mm) is fine.
    const double a60 = -60 * M_PI / 180;
    const float rx = static_cast<float>(-17.5 + (outer + 0.03) * std::cos(a60));
    const float ry = static_cast<float>((outer + 0.03) * std::sin(a60));
    CHECK(five_bar_ik(g, rx, ry, tf, tr) == IkStatus::out_of_reach_rear);
    // Inner edge, below the front motor.
    CHECK(five_bar_ik(g, 17.5f, -static_cast<float>(inner - 0.05), tf, tr) == IkStatus::out_of_reach_front);
}

TEST_CASE("IK near_singularity means the distal links are within the margin of collinear") {
    const FiveBarGeometry g = default_leg();
    FiveBarGeometry g0 = g;
    g0.singularity_margin_deg = 0.0f;
    const double sin_m = std::sin(5 * M_PI / 180);
    const float h = 0.5f * g.axis_separation_mm;
    int singular = 0, ok = 0;
    // The whole plane around the leg: with these lengths the distal links only approach
    // collinear with the foot level with or above the axes.
    for (float y = -120.0f; y <= 60.0f; y += 1.0f) {
        for (float x = -120.0f; x <= 120.0f; x += 1.0f) {
            float tf, tr;
            const IkStatus st = five_bar_ik(g, x, y, tf, tr);
            if (st != IkStatus::ok && st != IkStatus::near_singularity) continue;
            // Distal angle from the margin-free solution (when it exists).
            float tf0, tr0;
            const IkStatus st0 = five_bar_ik(g0, x, y, tf0, tr0);
            double s = -1.0;  // foot above the elbows: not the FK branch
            if (st0 == IkStatus::ok) {
                double efx, efy, erx, ery;
                elbow_of(g, h, tf0, efx, efy);
                elbow_of(g, -h, tr0, erx, ery);
                s = cross(efx - x, efy - y, erx - x, ery - y) / (g.distal_mm * g.distal_mm);
            }
            if (st == IkStatus::near_singularity) {
                ++singular;
                CHECK(s < sin_m + 1e-4);
            } else {
                ++ok;
                CHECK(s >= sin_m - 1e-4);
            }
        }
    }
    MESSAGE(singular << " near-singular and " << ok << " good targets");
    CHECK(singular > 0);
    CHECK(ok > 0);
}

TEST_CASE("IK rejects NaN and inf, FK too") {
    const FiveBarGeometry g = default_leg();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    float tf = 1, tr = 2;
    CHECK(five_bar_ik(g, nan, -80.0f, tf, tr) == IkStatus::not_finite);
    CHECK(five_bar_ik(g, 0.0f, nan, tf, tr) == IkStatus::not_finite);
    CHECK(five_bar_ik(g, inf, -80.0f, tf, tr) == IkStatus::not_finite);
    CHECK(five_bar_ik(g, 0.0f, -inf, tf, tr) == IkStatus::not_finite);
    FiveBarGeometry bad = g;
    bad.crank_mm = nan;
    CHECK(five_bar_ik(bad, 0.0f, -80.0f, tf, tr) == IkStatus::not_finite);
    CHECK(tf == 1.0f);
    CHECK(tr == 2.0f);
    float x = 7, y = 8;
    CHECK_FALSE(five_bar_fk(g, nan, 0.0f, x, y));
    CHECK_FALSE(five_bar_fk(g, 0.0f, inf, x, y));
    // Elbows further apart than two distal links cannot meet: 35 + 2*42 = 119 < 136 always meets,
    // so shrink the distal links.
    FiveBarGeometry shortd = g;
    shortd.distal_mm = 40.0f;
    CHECK_FALSE(five_bar_fk(shortd, 0.0f, static_cast<float>(M_PI), x, y));
    CHECK(x == 7.0f);
}

TEST_CASE("ik_status_name names every status") {
    CHECK(std::string(ik_status_name(IkStatus::ok)) == "ok");
    CHECK(std::string(ik_status_name(IkStatus::not_finite)) == "not_finite");
    CHECK(std::string(ik_status_name(IkStatus::out_of_reach_front)) == "out_of_reach_front");
    CHECK(std::string(ik_status_name(IkStatus::out_of_reach_rear)) == "out_of_reach_rear");
    CHECK(std::string(ik_status_name(IkStatus::near_singularity)) == "near_singularity");
    CHECK(std::string(ik_status_name(static_cast<IkStatus>(99))) == "unknown");
}

TEST_CASE("a negative margin admits the links slightly past collinear, as sin(angle) >= sin(margin)") {
    // Not a configuration the validators allow (margin in [0, 45) deg), but the IK's rule is
    // the sine test whatever the sign: with -3 deg the annulus is the 3 deg one and feet whose
    // distal links are up to 3 deg past straight (or folded) still solve. 40 mm distal links
    // (2 b < separation + 2 a) can be stretched into one line across the foot.
    FiveBarGeometry g = default_leg();
    g.singularity_margin_deg = -3.0f;
    g.distal_mm = 40.0f;
    int solved = 0, singular = 0, edge = 0;
    for (double y = -115.0; y <= 60.0; y += 0.73) {
        for (double x = -90.0; x <= 90.0; x += 0.71) {
            const double xr = std::round(x * 256.0) / 256.0, yr = std::round(y * 256.0) / 256.0;
            const Reference ref = reference_ik(xr, yr, -3.0, 40.0);
            float tf, tr;
            const int st = int(five_bar_ik(g, float(x), float(y), tf, tr));
            if (st != ref.status) {
                CAPTURE(x);
                CAPTURE(y);
                CHECK((ref.reach_slack < 0.01 || ref.sine_slack < 1e-4));
                ++edge;
                continue;
            }
            if (st == 0) ++solved;
            if (st == int(IkStatus::near_singularity)) ++singular;
        }
    }
    MESSAGE(solved << " solved, " << singular << " near-singular, " << edge << " at the edges");
    CHECK(solved > 10000);
    CHECK(singular > 0);
    CHECK(edge < 10);
}

// ---- The integer interface (the firmware's) --------------------------------------------------

namespace {
FiveBarGeometryQ q_leg(uint16_t d, uint16_t a, uint16_t b, int16_t margin) { return FiveBarGeometryQ{d, a, b, margin}; }
FiveBarGeometry f_leg(const FiveBarGeometryQ& q) {
    return FiveBarGeometry{q.axis_separation_cmm / 100.0f, q.crank_cmm / 100.0f, q.distal_cmm / 100.0f,
                           q.singularity_margin_cdeg / 100.0f};
}
// round(v * 65536) half away from zero, what angle_rad_to_q16 gives a float angle.
int32_t to_q16(float v) {
    return static_cast<int32_t>(v < 0 ? -std::floor(-v * 65536.0 + 0.5) : std::floor(v * 65536.0 + 0.5));
}
}  // namespace

TEST_CASE("integer IK equals the float IK bit for bit on the default leg (Q8 targets)") {
    const FiveBarGeometryQ gq = q_leg(3500, 4200, 6800, 500);
    const FiveBarGeometry gf = f_leg(gq);
    FiveBarSolverQ qik;
    int ok = 0, total = 0;
    for (int32_t y = -120 * 256; y <= 40 * 256; y += 97) {
        for (int32_t x = -120 * 256; x <= 120 * 256; x += 89) {
            float ff = 0, fr = 0;
            int32_t qf = 0, qr = 0;
            const IkStatus sf = five_bar_ik(gf, x / 256.0f, y / 256.0f, ff, fr);
            const IkStatus sq = qik.ik(gq, x, y, qf, qr);
            CAPTURE(x);
            CAPTURE(y);
            REQUIRE(sq == sf);
            CHECK(qik.reach(gq, x, y) == sq);
            if (sq == IkStatus::ok) {
                CHECK(qf == to_q16(ff));
                CHECK(qr == to_q16(fr));
                ++ok;
            }
            ++total;
        }
    }
    CHECK(ok > total / 5);
}

TEST_CASE("integer IK on other legs: the float IK's decisions away from the edges, its angles") {
    // Coarser and finer grids than the default (long legs: shift < 8; short legs: shift > 8),
    // odd lengths that are not on the grid, margins from 0 to 44.99 deg.
    const FiveBarGeometryQ legs[] = {q_leg(3500, 4200, 6800, 0),      q_leg(12000, 15000, 25000, 1000),
                                     q_leg(900, 1100, 1900, 4499),    q_leg(3333, 4111, 6777, 777),
                                     q_leg(20000, 30000, 30000, 300), q_leg(150, 300, 500, 250)};
    FiveBarSolverQ qik;
    for (const FiveBarGeometryQ& gq : legs) {
        const FiveBarGeometry gf = f_leg(gq);
        const double reach = (gq.crank_cmm + gq.distal_cmm) / 100.0;
        const int32_t span = static_cast<int32_t>(reach * 1.1 * 256);
        int agree = 0, ok = 0, n = 0;
        for (int32_t y = -span; y <= span / 3; y += span / 53) {
            for (int32_t x = -span; x <= span; x += span / 61) {
                float ff = 0, fr = 0;
                int32_t qf = 0, qr = 0;
                const IkStatus sf = five_bar_ik(gf, x / 256.0f, y / 256.0f, ff, fr);
                const IkStatus sq = qik.ik(gq, x, y, qf, qr);
                ++n;
                agree += sf == sq;
                if (sf == IkStatus::ok && sq == IkStatus::ok) {
                    ++ok;
                    CAPTURE(x);
                    CAPTURE(y);
                    // The same grid and lengths: the same solver steps (only the annulus
                    // bounds come from a different cosine).
                    CHECK(qf == to_q16(ff));
                    CHECK(qr == to_q16(fr));
                }
            }
        }
        CAPTURE(gq.crank_cmm);
        CHECK(ok > n / 20);
        CHECK(agree >= n - n / 100);  // only targets at an edge may differ (grid rounding)
    }
}

TEST_CASE("integer IK refuses unusable geometries and far targets without overflow") {
    int32_t f = 7, r = 9;
    FiveBarSolverQ qik;
    CHECK(qik.ik(q_leg(3500, 0, 6800, 500), 0, -80 * 256, f, r) == IkStatus::not_finite);
    CHECK(qik.ik(q_leg(3500, 4200, 0, 500), 0, -80 * 256, f, r) == IkStatus::not_finite);
    CHECK(qik.ik(q_leg(3500, 4200, 6800, 9001), 0, -80 * 256, f, r) == IkStatus::not_finite);
    CHECK(f == 7);
    CHECK(r == 9);
    const FiveBarGeometryQ g = q_leg(3500, 4200, 6800, 500);
    for (int32_t v : {INT32_MAX, INT32_MIN + 1, 1 << 30, -(1 << 30), 200 * 256}) {
        CHECK(qik.ik(g, v, -80 * 256, f, r) == IkStatus::out_of_reach_front);
        CHECK(qik.ik(g, 0, v, f, r) == IkStatus::out_of_reach_front);
    }
    // Tiny legs (the finest grid) and huge ones (the coarsest) still solve their own standing pose.
    CHECK(qik.ik(q_leg(10, 20, 30, 0), 0, -1 * 64, f, r) == IkStatus::ok);  // 0.25 mm below
    CHECK(qik.ik(q_leg(60000, 65535, 65535, 500), 0, -900 * 256, f, r) == IkStatus::ok);
}

TEST_CASE("the default firmware configuration's zero angles are the standing pose's") {
    FirmwareConfig fw;
    default_firmware_config(fw);
    int32_t f = 0, r = 0;
    FiveBarSolverQ qik;
    REQUIRE(qik.ik(leg_geometry(fw.geometry), 0, -80 * 256, f, r) == IkStatus::ok);
    const double f_cdeg = f / 65536.0 * 18000.0 / M_PI, r_cdeg = r / 65536.0 * 18000.0 / M_PI;
    for (uint8_t leg = 0; leg < 4; ++leg) {
        CHECK(std::fabs(fw.servo[2 * leg].zero_cdeg - f_cdeg) < 0.6);
        CHECK(std::fabs(fw.servo[2 * leg + 1].zero_cdeg - r_cdeg) < 0.6);
        CHECK(fw.servo[2 * leg].index == 2 * leg);
        CHECK(fw.servo[2 * leg + 1].index == 2 * leg + 1);
    }
    CHECK(int16_t(fw.servo[8].zero_cdeg) == 0);
    // The float defaults say the same things in float units.
    const RobotConfig def = default_robot_config();
    CHECK(uint16_t(fw.geometry.crank_cmm) == std::lround(def.leg.crank_mm * 100));
    CHECK(uint16_t(fw.geometry.distal_cmm) == std::lround(def.leg.distal_mm * 100));
    CHECK(uint16_t(fw.geometry.axis_separation_cmm) == std::lround(def.leg.axis_separation_mm * 100));
    CHECK(uint16_t(fw.geometry.singularity_margin_cdeg) == std::lround(def.leg.singularity_margin_deg * 100));
    CHECK(uint16_t(fw.geometry.stance_height_cmm) == std::lround(def.path.stance_height_mm * 100));
    CHECK(uint16_t(fw.geometry.swing_height_cmm) == std::lround(def.path.swing_height_mm * 100));
    CHECK(uint16_t(fw.geometry.back_amplitude_cdeg) == std::lround(def.path.back_amplitude_deg * 100));
    CHECK(uint16_t(fw.geometry.max_slew_deg_s) == std::lround(def.max_slew_deg_per_s));
    for (uint8_t ch = 0; ch < 9; ++ch) {
        CHECK(uint16_t(fw.servo[ch].scale_dus_per_rad) == std::lround(def.servo[ch].us_per_rad * 10));
        CHECK(int16_t(fw.servo[ch].zero_cdeg) == std::lround(def.servo[ch].zero_angle_rad * 18000.0 / M_PI));
        CHECK(uint16_t(fw.servo[ch].centre_us) == def.servo[ch].centre_us);
        CHECK(uint16_t(fw.servo[ch].min_us) == def.servo[ch].min_us);
        CHECK(uint16_t(fw.servo[ch].max_us) == def.servo[ch].max_us);
    }
}
