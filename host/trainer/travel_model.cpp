#include "trainer/travel_model.h"
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace gl::trainer {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

void TravelModel::add(double bend, double turn, double stride, double sway, bool trial) {
    if (trial && !from_trial) {
        // A probe's bend and turn give way to the trial's; its stride still counts.
        const double probe_stride = stride_mm;
        *this = TravelModel{};
        stride = std::max(stride, probe_stride);
    }
    from_trial = from_trial || trial;
    sway_mm = std::max(sway_mm, sway);
    // Circular mean of the bends (a gait walking backwards under "forward" measures near +pi
    // and -pi in turn: their plain mean would be 0).
    const double mean = known ? start_bend_rad : bend;
    const double n = walks;
    const double merged = wrap_pi(mean + wrap_pi(bend - mean) / (n + 1));
    bend_spread_rad = known ? std::max(bend_spread_rad, std::abs(wrap_pi(bend - mean))) : 0;
    start_bend_rad = merged;
    turn_rad_per_cycle = known ? (turn_rad_per_cycle * n + turn) / (n + 1) : turn;
    stride_mm = known ? std::max(stride_mm, stride) : stride;
    known = true;
    ++walks;
}

TravelMeasurement measure_travel(const Track& track, double period_s, double min_chord_mm) {
    TravelMeasurement m;
    std::vector<vision::PoseSample> v;
    for (const auto& s : track)
        if (s.valid) v.push_back(s);
    if (v.size() < 2 || !(period_s > 0)) return m;
    const double t0 = v.front().t_s;
    std::vector<double> dts;
    for (size_t i = 1; i < v.size(); ++i) dts.push_back(v[i].t_s - v[i - 1].t_s);
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2), dts.end());
    const double tol = std::max(period_s / 4, 0.75 * dts[dts.size() / 2]);

    // Positions at whole cycles.
    std::vector<PathPoint> at;
    std::vector<size_t> at_index;
    size_t j = 0;
    for (int k = 0;; ++k) {
        const double t = t0 + k * period_s;
        if (t > v.back().t_s + tol) break;
        while (j + 1 < v.size() && std::abs(v[j + 1].t_s - t) <= std::abs(v[j].t_s - t)) ++j;
        if (std::abs(v[j].t_s - t) > tol) break;  // a gap in the track: measure what came before
        at.push_back({v[j].x_mm, v[j].y_mm});
        at_index.push_back(j);
    }
    if (at.size() < 2) {
        const double dx = v.back().x_mm - v.front().x_mm, dy = v.back().y_mm - v.front().y_mm;
        if (std::hypot(dx, dy) < min_chord_mm) return m;
        m.ok = true;
        m.start_angle_rad = std::atan2(dy, dx);
        m.stride_mm = std::hypot(dx, dy) / std::max(1e-3, (v.back().t_s - t0) / period_s);
        return m;
    }
    // The steps' angles, unwrapped, weighted by their length (a step that barely moved says
    // little about where the gait goes).
    double sw = 0, sk = 0, sa = 0, skk = 0, ska = 0, prev = NAN;
    const int steps = static_cast<int>(at.size()) - 1;
    for (int k = 0; k < steps; ++k) {
        const double dx = at[k + 1].x_mm - at[k].x_mm, dy = at[k + 1].y_mm - at[k].y_mm;
        const double len = std::hypot(dx, dy);
        if (len < 1.0) continue;
        double a = std::atan2(dy, dx);
        if (!std::isnan(prev)) a = prev + wrap_pi(a - prev);
        prev = a;
        const double x = k + 0.5;
        sw += len;
        sk += len * x;
        sa += len * a;
        skk += len * x * x;
        ska += len * x * a;
    }
    const double chord = std::hypot(at.back().x_mm - at.front().x_mm, at.back().y_mm - at.front().y_mm);
    if (sw == 0 || chord < min_chord_mm) return m;
    m.ok = true;
    m.cycles = steps;
    // The longest step: a trial starts from standing, and one cut short by the guard or by
    // the end of the track has its slow first step count for more.
    m.stride_mm = 0;
    for (int k = 0; k < steps; ++k)
        m.stride_mm = std::max(m.stride_mm, std::hypot(at[k + 1].x_mm - at[k].x_mm, at[k + 1].y_mm - at[k].y_mm));
    // The sway: each sample's distance from the step of its cycle.
    m.sway_mm = 0;
    for (int k = 0; k < steps; ++k) {
        const PathPoint a = at[k], b = at[k + 1];
        const double ex = b.x_mm - a.x_mm, ey = b.y_mm - a.y_mm, len2 = ex * ex + ey * ey;
        for (size_t i = at_index[k]; i <= at_index[k + 1]; ++i) {
            const double px = v[i].x_mm - a.x_mm, py = v[i].y_mm - a.y_mm;
            const double u = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
            m.sway_mm = std::max(m.sway_mm, std::hypot(px - u * ex, py - u * ey));
        }
    }
    const double den = sw * skk - sk * sk;
    if (steps >= 2 && den > 1e-9) {
        m.turn_rad_per_cycle = (sw * ska - sk * sa) / den;
        m.start_angle_rad = wrap_pi((sa - m.turn_rad_per_cycle * sk) / sw);
    } else {
        m.start_angle_rad = wrap_pi(sa / sw - 0.5 * m.turn_rad_per_cycle);
    }
    return m;
}

std::vector<PathPoint> predict_path(const TravelModel& m, double x_mm, double y_mm, double heading_rad, int direction,
                                    int cycles) {
    std::vector<PathPoint> p{{x_mm, y_mm}};
    const double start = heading_rad + (direction < 0 ? M_PI : 0) + m.start_bend_rad;
    for (int k = 0; k < cycles; ++k) {
        const double a = start + m.turn_rad_per_cycle * (k + 0.5);
        p.push_back({p.back().x_mm + m.stride_mm * std::cos(a), p.back().y_mm + m.stride_mm * std::sin(a)});
    }
    return p;
}

}  // namespace gl::trainer
