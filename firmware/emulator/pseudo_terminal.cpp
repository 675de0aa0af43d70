#include "pseudo_terminal.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

namespace gl::emu {
namespace {

std::runtime_error sys_error(const std::string& what) {
    return std::runtime_error("pty: " + what + ": " + std::strerror(errno));
}

void set_raw(int fd, const std::string& path) {
    termios tio{};
    if (tcgetattr(fd, &tio) != 0) throw sys_error("tcgetattr " + path);
    cfmakeraw(&tio);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    if (tcsetattr(fd, TCSANOW, &tio) != 0) throw sys_error("tcsetattr " + path);
}

}  // namespace

PseudoTerminal::PseudoTerminal(const std::string& symlink_path) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0) throw sys_error("posix_openpt");
    try {
        if (grantpt(master_) != 0) throw sys_error("grantpt");
        if (unlockpt(master_) != 0) throw sys_error("unlockpt");
        char name[128];
        if (ptsname_r(master_, name, sizeof name) != 0) throw sys_error("ptsname_r");
        slave_path_ = name;
        own_slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
        if (own_slave_ < 0) throw sys_error("open " + slave_path_);
        set_raw(own_slave_, slave_path_);
        // Watch only after our own open, so the count is of other processes' opens.
        inotify_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
        if (inotify_ < 0) throw sys_error("inotify_init1");
        if (inotify_add_watch(inotify_, name, IN_OPEN | IN_CLOSE) < 0)
            throw sys_error("inotify_add_watch " + slave_path_);
        if (!symlink_path.empty()) set_symlink(symlink_path);
    } catch (...) {
        if (inotify_ >= 0) ::close(inotify_);
        if (own_slave_ >= 0) ::close(own_slave_);
        ::close(master_);
        throw;
    }
}

void PseudoTerminal::set_symlink(const std::string& symlink_path) {
    struct stat st {};
    if (lstat(symlink_path.c_str(), &st) == 0) {
        if (!S_ISLNK(st.st_mode))
            throw std::runtime_error("pty: --symlink " + symlink_path +
                                     " exists and is not a symlink; not replacing it");
        if (::unlink(symlink_path.c_str()) != 0) throw sys_error("unlink old symlink " + symlink_path);
    }
    if (::symlink(slave_path_.c_str(), symlink_path.c_str()) != 0)
        throw sys_error("symlink " + symlink_path + " -> " + slave_path_);
    if (!symlink_path_.empty() && symlink_path_ != symlink_path) ::unlink(symlink_path_.c_str());
    symlink_path_ = symlink_path;
}

PseudoTerminal::~PseudoTerminal() {
    if (!symlink_path_.empty()) ::unlink(symlink_path_.c_str());
    if (inotify_ >= 0) ::close(inotify_);
    if (own_slave_ >= 0) ::close(own_slave_);
    if (master_ >= 0) ::close(master_);
}

size_t PseudoTerminal::read_some(uint8_t* buf, size_t max) {
    if (max == 0) return 0;
    const ssize_t n = ::read(master_, buf, max);
    if (n > 0) return static_cast<size_t>(n);
    // EAGAIN: nothing waiting. EIO cannot happen while our own slave fd is open.
    return 0;
}

size_t PseudoTerminal::write_some(const uint8_t* buf, size_t n) {
    if (n == 0) return 0;
    const ssize_t k = ::write(master_, buf, n);
    return k > 0 ? static_cast<size_t>(k) : 0;  // EAGAIN: the slave's input queue is full
}

void PseudoTerminal::service() {
    alignas(inotify_event) char events[1024];
    for (;;) {
        const ssize_t n = ::read(inotify_, events, sizeof events);
        if (n <= 0) break;
        for (char* p = events; p < events + n;) {
            const auto* e = reinterpret_cast<const inotify_event*>(p);
            if (e->mask & IN_OPEN) ++listeners_;
            if (e->mask & IN_CLOSE) --listeners_;
            if (e->mask & IN_Q_OVERFLOW) listeners_ = 1;  // lost track: assume someone listens
            p += sizeof(inotify_event) + e->len;
        }
    }
    if (listeners_ < 0) listeners_ = 0;
    if (listeners_ == 0) {
        uint8_t sink[512];
        ssize_t n;
        while ((n = ::read(own_slave_, sink, sizeof sink)) > 0) drained_ += static_cast<uint64_t>(n);
    }
}

}  // namespace gl::emu
