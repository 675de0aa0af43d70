#include "twin/battery.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace gl::twin {
namespace {

// One AA NiMH cell at a low discharge rate (0.2 C): state of charge -> open-circuit volts. A
// typical curve of the published AA NiMH data sheets (eneloop, Energizer), read at the points
// below: the fast fall of a fresh charge, the long plateau, the knee below 20 %.
struct CurvePoint {
    double soc, v;
};
constexpr std::array<CurvePoint, 12> kNimhCurve{{{0.00, 1.00},
                                                 {0.05, 1.10},
                                                 {0.10, 1.15},
                                                 {0.20, 1.19},
                                                 {0.30, 1.21},
                                                 {0.40, 1.23},
                                                 {0.50, 1.24},
                                                 {0.60, 1.25},
                                                 {0.70, 1.26},
                                                 {0.80, 1.28},
                                                 {0.90, 1.31},
                                                 {1.00, 1.38}}};
constexpr double kOverDischargeVPerSoc = 8.0;   // 0.08 V per percent past empty
constexpr double kLowSocKnee = 0.2;             // below: the resistance rises ...
constexpr double kEmptyResistanceFactor = 2.5;  // ... to 2.5 x at empty

}  // namespace

BatteryPack::BatteryPack(const BatterySpec& spec) : spec_(spec) {
    if (!(spec.capacity_mah >= 0)) throw std::invalid_argument("twin: battery capacity_mah must be >= 0");
    if (spec.cells < 1 || spec.cells > 12)
        throw std::invalid_argument("twin: battery cells = " + std::to_string(spec.cells) + ", must be in [1, 12]");
    if (!(spec.cell_ohm >= 0)) throw std::invalid_argument("twin: battery cell_ohm must be >= 0");
    if (!(spec.initial_soc > 0 && spec.initial_soc <= 1))
        throw std::invalid_argument("twin: battery initial_soc must be in (0, 1]");
    if (!(spec.board_ma >= 0)) throw std::invalid_argument("twin: battery board_ma must be >= 0");
    soc_ = spec.initial_soc;
}

double BatteryPack::cell_ocv_v(double soc) {
    if (soc <= 0) return std::max(0.0, kNimhCurve.front().v + kOverDischargeVPerSoc * soc);
    if (soc >= 1) return kNimhCurve.back().v;
    for (size_t i = 1; i < kNimhCurve.size(); ++i) {
        const CurvePoint& a = kNimhCurve[i - 1];
        const CurvePoint& b = kNimhCurve[i];
        if (soc <= b.soc) return a.v + (b.v - a.v) * (soc - a.soc) / (b.soc - a.soc);
    }
    return kNimhCurve.back().v;
}

double BatteryPack::open_circuit_v() const { return spec_.cells * cell_ocv_v(soc_); }

double BatteryPack::resistance_ohm() const {
    const double r_full = spec_.cells * spec_.cell_ohm;
    if (soc_ >= kLowSocKnee) return r_full;
    const double depth = std::min(1.0, (kLowSocKnee - soc_) / kLowSocKnee);
    return r_full * (1.0 + (kEmptyResistanceFactor - 1.0) * depth);
}

double BatteryPack::terminal_v(double current_ma) const {
    return std::max(0.0, open_circuit_v() - resistance_ohm() * current_ma * 1e-3);
}

void BatteryPack::draw(double current_ma, double dt_s) {
    if (!enabled()) return;
    const double mah = current_ma * dt_s / 3600.0;
    used_mah_ += mah;
    soc_ -= mah / spec_.capacity_mah;
}

void BatteryPack::swap() {
    soc_ = spec_.initial_soc;
    used_mah_ = 0;
}

}  // namespace gl::twin
