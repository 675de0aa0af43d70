// SPEC 2: the five-bar IK against its FK, the knee branch, and every rejection.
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

}  // namespace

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
    CHECK(five_bar_ik(g, 17.5f, -static_cast<float>(inner - 0.05), tf, tr) ==
          IkStatus::out_of_reach_front);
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
