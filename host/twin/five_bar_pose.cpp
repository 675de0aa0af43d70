#include "twin/five_bar_pose.h"

#include <cmath>

namespace gl::twin {
namespace {

struct P2 {
    double x, y;
};

// Intersection of circle(a, ra) and circle(b, rb) on the counter-clockwise side of a -> b.
std::optional<P2> circle_meet_ccw(P2 a, double ra, P2 b, double rb) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double d = std::hypot(dx, dy);
    if (!(d > 1e-9) || d > ra + rb || d < std::fabs(ra - rb)) return std::nullopt;
    const double along = (d * d + ra * ra - rb * rb) / (2.0 * d);
    const double h = std::sqrt(std::max(0.0, ra * ra - along * along));
    const double ux = dx / d, uy = dy / d;
    return P2{a.x + along * ux - h * uy, a.y + along * uy + h * ux};
}

FiveBarPose finish(P2 mf, P2 mr, P2 ef, P2 er, P2 foot) {
    FiveBarPose p{};
    p.theta_front = std::atan2(ef.y - mf.y, ef.x - mf.x);
    p.theta_rear = std::atan2(er.y - mr.y, er.x - mr.x);
    p.phi_front = std::atan2(foot.y - ef.y, foot.x - ef.x);
    p.phi_rear = std::atan2(foot.y - er.y, foot.x - er.x);
    p.foot_x_mm = foot.x;
    p.foot_y_mm = foot.y;
    return p;
}

}  // namespace

std::optional<FiveBarPose> five_bar_pose_from_foot(const FiveBarGeometry& g, double x, double y) {
    const P2 mf{g.axis_separation_mm / 2.0, 0.0}, mr{-g.axis_separation_mm / 2.0, 0.0}, foot{x, y};
    // Front elbow ahead of the line front motor -> foot: for a foot below, that is the
    // counter-clockwise side of motor -> foot; the rear elbow is on the clockwise side, i.e.
    // the counter-clockwise side of foot -> motor.
    auto ef = circle_meet_ccw(mf, g.crank_mm, foot, g.distal_mm);
    auto er = circle_meet_ccw(foot, g.distal_mm, mr, g.crank_mm);
    if (!ef || !er) return std::nullopt;
    return finish(mf, mr, *ef, *er, foot);
}

std::optional<FiveBarPose> five_bar_pose_from_motors(const FiveBarGeometry& g, double tf, double tr) {
    const P2 mf{g.axis_separation_mm / 2.0, 0.0}, mr{-g.axis_separation_mm / 2.0, 0.0};
    const P2 ef{mf.x + g.crank_mm * std::cos(tf), mf.y + g.crank_mm * std::sin(tf)};
    const P2 er{mr.x + g.crank_mm * std::cos(tr), mr.y + g.crank_mm * std::sin(tr)};
    // Foot below the elbows: counter-clockwise of front elbow -> rear elbow.
    auto foot = circle_meet_ccw(ef, g.distal_mm, er, g.distal_mm);
    if (!foot) return std::nullopt;
    return finish(mf, mr, ef, er, *foot);
}

}  // namespace gl::twin
