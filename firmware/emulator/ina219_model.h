// Register-level model of the TI INA219 current/power monitor (datasheet SBOS448), seen from
// the I2C bus. Platform-free (no OS, no allocation) so the host emulator and the simavr HIL
// board share it.
//
// Modelled:
//  - registers 0x00..0x05, pointer register, big-endian 16-bit reads repeated for long reads;
//  - configuration reset value 0x399F, RST bit (bit 15) resets every register and self-clears,
//    bit 14 reads 0;
//  - PGA (bits 12:11) ranges +-40/80/160/320 mV; the shunt register (10 uV LSB, two's
//    complement) saturates at the range's full scale;
//  - BRNG (bit 13) 16 V / 32 V bus range, bus register = counts << 3 (4 mV LSB) with CNVR
//    (bit 1) and OVF (bit 0); the bus value saturates at the range's full scale;
//  - BADC/SADC resolution 9..12 bit (quantised: the register keeps its LSB, the low
//    12 - bits bits read 0) and averaging of 2..128 samples (averages the optional ADC noise);
//  - MODE: power-down and ADC-off do not convert; triggered modes convert once per write of
//    the configuration register; continuous modes convert on every set_truth();
//  - current = shunt * calibration / 4096 (int16, saturating, sets OVF), power =
//    |current| * bus counts / 5000 (uint16, saturating, sets OVF), both 0 while calibration
//    is 0; calibration bit 0 is read-only 0; CNVR clears when the power register is read or
//    the configuration is written.
// Not modelled: conversion timing (a conversion completes at once; conversion_time_us()
// tells what the real part would take), the SMBus alert, the bus/shunt input filters.
#pragma once
#include <stddef.h>
#include <stdint.h>

namespace gl {
namespace emu {

class Ina219Model {
public:
    enum Reg : uint8_t { kConfig = 0, kShunt = 1, kBus = 2, kPower = 3, kCurrent = 4, kCalibration = 5 };
    static constexpr uint16_t kConfigReset = 0x399F;
    static constexpr uint8_t kRegCount = 6;

    explicit Ina219Model(float shunt_ohm = 0.1f);

    // The physical truth at the sensor's pins: current through the shunt (mA, positive from
    // IN+ to IN-) and bus voltage (V, IN- to ground). Runs a conversion in continuous modes.
    void set_truth(float current_ma, float bus_v);
    void set_present(bool present);  // absent: NACKs its address
    void set_nack(bool nack);        // broken: ACKs its address, NACKs every data byte and read

    // I2C semantics. on_write with n == 0 is the address phase of a write (ACK or not);
    // [reg] sets the pointer, [reg, msb, lsb] writes the register. Returns false (NACK) when
    // absent or nacking, for a register beyond 0x05, a write to a read-only register, or a
    // length other than 0, 1 or 3.
    bool on_write(const uint8_t* data, size_t n);
    // Fills n bytes with the pointed register, big-endian, repeated. false (NACK) when absent
    // or nacking.
    bool on_read(uint8_t* data, size_t n);
    uint16_t reg(uint8_t r) const;

    // Extras for tests and benches (not part of the I2C surface).
    // Gaussian ADC noise added to every sample before averaging (0 = none, the default).
    void set_adc_noise(float shunt_sigma_uv, float bus_sigma_mv, uint32_t seed);
    uint8_t pointer() const { return pointer_; }
    uint32_t conversions() const { return conversions_; }
    bool present() const { return present_; }
    bool nacking() const { return nack_; }
    float shunt_ohm() const { return shunt_ohm_; }
    // What one conversion takes on the real part for an ADC field value (BADC or SADC).
    static uint32_t conversion_time_us(uint8_t adc_field);

private:
    void reset_registers();
    void convert(bool shunt, bool bus);
    float gaussian();

    float shunt_ohm_;
    float truth_ma_ = 0.0f;
    float truth_bus_v_ = 0.0f;
    uint16_t regs_[kRegCount] = {};
    uint8_t pointer_ = 0;
    bool present_ = true;
    bool nack_ = false;
    uint32_t conversions_ = 0;
    float shunt_sigma_uv_ = 0.0f;
    float bus_sigma_mv_ = 0.0f;
    uint32_t rng_ = 1;
};

}  // namespace emu
}  // namespace gl
