#include "trainer/battery_monitor.h"
#include <cmath>
#include <cstdlib>
#include "trainer/plain_number.h"

namespace gl::trainer {
namespace {
constexpr std::size_t kTrend = 8;  // trials in the trend fit
}

std::optional<double> BatteryMonitor::summary_figure(const std::string& s, const std::string& name) {
    const std::string key = name + "=";
    std::size_t p = s.find(key);
    if (p == std::string::npos) return std::nullopt;
    const char* begin = s.c_str() + p + key.size();
    char* end = nullptr;
    double v = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(v) || v <= 0) return std::nullopt;  // 0: no frames
    return v;
}

void BatteryMonitor::trial_finished(const std::string& telemetry_summary) {
    auto v = summary_figure(telemetry_summary, "mean_bus_mv");
    if (!v) return;
    load_mv_.push_back(*v);
    while (load_mv_.size() > kTrend) load_mv_.pop_front();
}

double BatteryMonitor::predicted_next_min_mv() const {
    const std::size_t n = load_mv_.size();
    if (n < 3) return NAN;
    // Least-squares line through (k, mv), k = 0..n-1, evaluated at k = n.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < n; ++k) {
        double x = static_cast<double>(k), y = load_mv_[k];
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    double dn = static_cast<double>(n);
    double slope = (dn * sxy - sx * sy) / (dn * sxx - sx * sx);
    double icpt = (sy - slope * sx) / dn;
    // A rising trend (a battery recovering at rest) predicts no more than the last trial.
    return std::min(icpt + slope * dn, load_mv_.back() + std::max(0.0, slope));
}

std::optional<std::string> BatteryMonitor::check(const std::optional<BatteryReading>& now) const {
    if (now && !now->servos_on && now->bus_mv < cfg_.battery_low_mv)
        return "battery low: " + plain_number(now->bus_mv / 1000, 3) + " V (" + "at rest, limit " +
               plain_number(cfg_.battery_low_mv / 1000, 3) + " V)";
    double next = predicted_next_min_mv();
    if (std::isfinite(next) && next < kFirmwareLowBatteryMv + cfg_.battery_margin_mv)
        return "battery running out: the next trial is expected to average " + plain_number(next / 1000, 3) +
               " V under load (cut-off " + plain_number(kFirmwareLowBatteryMv / 1000, 3) + " V + " +
               plain_number(cfg_.battery_margin_mv, 4) + " mV margin)";
    return std::nullopt;
}

bool BatteryMonitor::recovered(const std::optional<BatteryReading>& now, double now_s) {
    if (!now || now->bus_mv < cfg_.battery_resume_mv) {
        good_since_s_.reset();
        return false;
    }
    if (!good_since_s_) good_since_s_ = now_s;
    if (now_s - *good_since_s_ < cfg_.battery_recover_s) return false;
    reset();
    return true;
}

void BatteryMonitor::reset() {
    load_mv_.clear();
    good_since_s_.reset();
}

}  // namespace gl::trainer
