#include "file_storage.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace gl::emu {
namespace {

std::runtime_error file_error(const std::string& path, const std::string& what) {
    return std::runtime_error("eeprom file " + path + ": " + what +
                              (errno ? std::string(": ") + std::strerror(errno) : ""));
}

}  // namespace

FileStorage::FileStorage(const std::string& path) : path_(path) {
    data_.fill(0xFF);
    if (path_.empty()) return;
    errno = 0;
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw file_error(path_, "cannot open or create");
    struct stat st {};
    if (fstat(fd_, &st) != 0) {
        ::close(fd_);
        throw file_error(path_, "cannot stat");
    }
    if (st.st_size == 0) {
        // First use: a blank EEPROM.
        if (::pwrite(fd_, data_.data(), kSize, 0) != kSize || ::fsync(fd_) != 0) {
            ::close(fd_);
            throw file_error(path_, "cannot initialise blank image");
        }
    } else if (st.st_size != kSize) {
        ::close(fd_);
        errno = 0;
        throw file_error(path_, "has " + std::to_string(st.st_size) + " bytes, expected " + std::to_string(kSize) +
                                    " (not an EEPROM image of this board)");
    } else if (::pread(fd_, data_.data(), kSize, 0) != kSize) {
        ::close(fd_);
        throw file_error(path_, "cannot read image");
    }
}

FileStorage::~FileStorage() {
    if (fd_ >= 0) ::close(fd_);
}

bool FileStorage::read(uint16_t addr, uint8_t* buf, uint16_t n) {
    if (static_cast<uint32_t>(addr) + n > kSize) return false;
    std::memcpy(buf, data_.data() + addr, n);
    return true;
}

bool FileStorage::write(uint16_t addr, const uint8_t* buf, uint16_t n) {
    if (static_cast<uint32_t>(addr) + n > kSize) return false;
    for (uint16_t i = 0; i < n; ++i) {
        if (data_[addr + i] == buf[i]) continue;
        data_[addr + i] = buf[i];
        ++cell_writes_[addr + i];
        ++total_writes_;
    }
    if (fd_ < 0 || n == 0) return true;
    return ::pwrite(fd_, data_.data() + addr, n, addr) == n && ::fsync(fd_) == 0;
}

}  // namespace gl::emu
