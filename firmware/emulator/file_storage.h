// hal::Storage of the emulated board: the ATmega328P's 1024-byte EEPROM, kept in memory or in
// a file. A missing file is created blank (every byte 0xFF, like an erased EEPROM); every
// write goes through to the file at once and is fsync'ed, so a killed emulator keeps what the
// firmware stored, as the real EEPROM would.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "core/hal.h"

namespace gl::emu {

class FileStorage final : public hal::Storage {
public:
    static constexpr uint16_t kSize = 1024;

    // Empty path: in memory only. Throws std::runtime_error (naming the file) when the file
    // cannot be opened/created or has a size other than kSize.
    explicit FileStorage(const std::string& path = "");
    ~FileStorage();
    FileStorage(const FileStorage&) = delete;
    FileStorage& operator=(const FileStorage&) = delete;

    uint16_t size() const override { return kSize; }
    // False when [addr, addr + n) leaves the EEPROM (or the file write fails).
    bool read(uint16_t addr, uint8_t* buf, uint16_t n) override;
    bool write(uint16_t addr, const uint8_t* buf, uint16_t n) override;

    const std::string& path() const { return path_; }
    // Erase/write cycles per cell (the real part is rated for 100 000): bytes whose value
    // did not change are not rewritten, as avr-libc's eeprom_update_* does.
    uint32_t cell_writes(uint16_t addr) const { return addr < kSize ? cell_writes_[addr] : 0; }
    uint64_t total_writes() const { return total_writes_; }

private:
    std::string path_;
    int fd_ = -1;
    std::array<uint8_t, kSize> data_;
    std::array<uint32_t, kSize> cell_writes_{};
    uint64_t total_writes_ = 0;
};

}  // namespace gl::emu
