// spec §2: inverse and forward kinematics of the symmetric five-bar leg.
//
// Leg frame: x forward, y up, origin midway between the motor axes. The front motor sits at
// (+d/2, 0), the rear motor at (-d/2, 0). Each crank (length crank_mm) ends at an elbow; the two
// distal links (distal_mm) meet at the foot. Motor angles are radians from +x, counter-clockwise.
// The knees are kept outside: the front elbow lies ahead of the line front motor -> foot, the
// rear elbow behind the line rear motor -> foot.
#pragma once
#include <stdint.h>
#include "core/types.h"

namespace gl {

enum class IkStatus : uint8_t {
    ok = 0,
    not_finite,          // NaN or infinite target (or geometry)
    out_of_reach_front,  // |P - front motor| outside the crank+distal annulus shrunk by the margin
    out_of_reach_rear,   // same for the rear motor
    near_singularity,    // the distal links at the foot within the margin of collinear
};

// Solves for the motor angles; on any status other than ok the outputs are left untouched.
// The target is rejected, never clamped:
//  - out_of_reach_*: the angle between crank and distal link at that elbow must stay within
//    [margin, 180 deg - margin] (0 or 180 deg = crank and distal collinear, the annulus edge);
//  - near_singularity: the angle between the two distal links at the foot must stay within
//    [margin, 180 deg - margin] with the foot below the elbows (the branch five_bar_fk returns).
// Implementation: exact-integer fixed point (core/fast_math.h), identical on the host and the
// AVR: the target is rounded to the grid 2^-shift mm (shift = 8, 1/256 mm, for the default leg;
// chosen so the reach fits 30000 steps), the annulus test is exact on that grid; each motor's
// triangle (motor, elbow, foot) comes from Heron's form (no cancellation at the annulus edges)
// with one 16-bit square root, and its angles from a table-driven 16-bit atan2; no division, no
// float arithmetic besides the two conversions in and out. Angles within 1.2e-4 rad (0.007 deg)
// of the exact solution for the rounded target while the distal link is at most twice the crank
// (the default leg: 1.1e-4 rad); a much longer distal link costs bits of the crank's vector
// (3e-4 rad at 7x, 4e-4 rad at 10x). Decisions near the singularity margin can differ from
// exact arithmetic by ~1e-4 in sin(angle). A geometry whose reach exceeds 30 m is refused as
// not_finite.
//
// Everything the solver derives from the lengths and the margin is kept by a solver object
// (FiveBarSolver, FiveBarSolverQ below) between calls with the same geometry, and rebuilt when
// the geometry differs from the one it was built for. The IK has no state of its own: each
// caller owns its solvers (gl::Firmware one for its geometry, a host thread or a bench its own),
// so two boards in one process, or threads solving at the same time, never share one.
//
// This function solves with a solver of its own, built for this one call (a few float
// operations: nothing on the host, where it is used); callers that solve many targets can keep a
// FiveBarSolver instead.
IkStatus five_bar_ik(const FiveBarGeometry& g, float x, float y, float& theta_front, float& theta_rear);

// What the solver derives from a geometry alone, in its fixed-point frame (five_bar_ik.cpp says
// what each field is). Zero as a solver starts: that is the all-zero geometry's own cache (no
// crank, unusable), so the all-zero key needs no flag of its own.
struct FiveBarConstants {
    bool usable;                // the reach fits the fixed-point frame
    uint8_t shift;              // the grid: 2^-shift mm
    int32_t half_sep_q;         // d/2
    int32_t reach_q;            // floor(sqrt(max2)): larger |coordinate| is out of reach
    uint32_t min2, max2;        // shrunk annulus, squared
    int32_t k2;                 // a^2 - b^2
    uint32_t abs_k2;            // |a^2 - b^2|
    uint32_t inner2, outer2;    // (a - b)^2, (a + b)^2
    int32_t margin_q20;         // singularity margin, Q20 radians
    int32_t span_q20;           // pi - 2 margin: the accepted foot angles' extent
    uint32_t bound_x, bound_y;  // |x|, |y| beyond: front out (float bits; Q8 in FiveBarSolverQ)
};

// five_bar_ik with its constants kept for the last geometry (keyed by its 16 bytes).
class FiveBarSolver {
public:
    IkStatus ik(const FiveBarGeometry& g, float x, float y, float& theta_front, float& theta_rear);

private:
    void rebuild(const FiveBarGeometry& g);
    FiveBarConstants c_{};
    uint32_t key_[4]{};     // the geometry c_ was built for, as bytes
    uint32_t exp_add_ = 0;  // fm::float_exp_add(c_.shift)
};

// ---- The integer interface (the firmware's: no float anywhere) ---------------------------------
// The leg geometry in the wire's units (shared/protocol GeometryWire).
struct FiveBarGeometryQ {
    uint16_t axis_separation_cmm;  // 0.01 mm
    uint16_t crank_cmm;
    uint16_t distal_cmm;
    int16_t singularity_margin_cdeg;  // 0.01 deg; |margin| <= 90 deg, else the geometry is unusable
};

// The firmware's solver: its constants kept for the last integer geometry (keyed by its 8
// bytes), derived from the integer lengths in integers only (cosine by a Taylor series, an
// integer square root), equal to the float geometry's for the same lengths in mm (exactly for
// lengths on the grid, e.g. the default leg) up to the cosine's last bits. Constant-initialised
// (zero), so a firmware object holding one stays in .bss.
class FiveBarSolverQ {
public:
    // five_bar_ik for a target in Q8 mm (1/256 mm, the integer foot path's unit); the angles in
    // Q16 rad (the solver's Q20 rounded half away from zero), untouched unless ok. not_finite:
    // a zero length or a margin beyond +-90 deg.
    IkStatus ik(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8, int32_t& front_q16, int32_t& rear_q16);
    // ik's status without the angles (bit-identical decision, ~20 % cheaper): for the
    // validators, which only need to know whether a target is accepted.
    IkStatus reach(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8);

private:
    IkStatus solve(const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8, int32_t* front_q16, int32_t* rear_q16);
    void rebuild(const FiveBarGeometryQ& g);
    FiveBarConstants c_{};
    uint16_t key_[4]{};  // the geometry c_ was built for, as bytes
};

// Foot position for the given motor angles: the intersection of the two distal circles that lies
// below the elbows (clockwise of the rear->front elbow direction). False when the elbows are too
// far apart or coincide (no such foot), or on non-finite input; outputs then untouched.
bool five_bar_fk(const FiveBarGeometry& g, float theta_front, float theta_rear, float& x, float& y);

// Short lowercase name for logs and error messages ("ok", "out_of_reach_front", ...).
const char* ik_status_name(IkStatus s);

}  // namespace gl
