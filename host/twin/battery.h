// The servo battery of the twin: a pack of NiMH AA cells in series that discharges over a session.
// Off by default (capacity 0): the twin's supply is then the ideal source of PowerSupply.
//
// Model (docs/simworld.md, "Faults"):
//  - state of charge soc = 1 - drawn charge / capacity, counted every physics step from the
//    current the pack delivers (the servos' through the INA219 shunt plus the board's own draw);
//  - open-circuit voltage per cell from a typical low-rate NiMH discharge curve (table in
//    battery.cpp: 1.38 V full, a plateau of 1.21-1.28 V from 30 to 80 %, 1.15 V at 10 %, 1.00 V
//    empty), linear between the points; past empty (over-discharge) it falls by 0.08 V per
//    percent of capacity, to 0 V at most;
//  - internal resistance: cell_ohm per cell at full charge, rising linearly to 2.5 x below 20 %
//    (the rise of a nearly empty NiMH cell);
//  - terminal voltage = cells x OCV(soc) - R(soc) x current.
// Not modelled: temperature, the recovery of a rested cell, the servos' torque falling with the
// voltage.
#pragma once

namespace gl::twin {

struct BatterySpec {
    double capacity_mah = 0;   // 0: no battery, the ideal supply of PowerSupply
    int cells = 4;             // 4 x AA NiMH: 4.8 V nominal, the MG90S's 4.8-6 V range
    double cell_ohm = 0.03;    // per cell at full charge (AA NiMH: 20-40 mOhm)
    double initial_soc = 1.0;  // state of charge at start and after a swap
    double board_ma = 0;       // drawn from the pack besides the servos (not through the shunt)
};

class BatteryPack {
public:
    explicit BatteryPack(const BatterySpec& spec);

    // One cell's open-circuit voltage at a state of charge (may be below 0: over-discharged).
    static double cell_ocv_v(double soc);

    bool enabled() const { return spec_.capacity_mah > 0; }
    double soc() const { return soc_; }
    double used_mah() const { return used_mah_; }  // since the last swap
    double open_circuit_v() const;
    double resistance_ohm() const;
    // Terminal voltage while delivering current_ma (the pack's whole current).
    double terminal_v(double current_ma) const;
    // Delivers current_ma for dt_s.
    void draw(double current_ma, double dt_s);
    // A fresh pack of the same spec (initial_soc).
    void swap();
    const BatterySpec& spec() const { return spec_; }

private:
    BatterySpec spec_;
    double soc_ = 1;
    double used_mah_ = 0;
};

}  // namespace gl::twin
