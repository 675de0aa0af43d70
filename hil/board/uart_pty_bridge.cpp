#include "uart_pty_bridge.h"

#include <avr_uart.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sim_avr.h>
#include <sim_io.h>
#include <sim_irq.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gl::hil {

namespace {
const char* kIrqNames[2] = {"8<pty.in", "8>pty.out"};
enum { kIn = 0, kOut = 1 };
}  // namespace

UartPtyBridge::UartPtyBridge(avr_t* avr, const std::string& symlink_path, bool watch_open, uint64_t stop_after)
    : avr_(avr), watch_open_(watch_open), stop_after_(stop_after) {
    char name[256];
    if (openpty(&master_, &slave_keep_, name, nullptr, nullptr) != 0)
        throw std::runtime_error(std::string("openpty failed: ") + std::strerror(errno));
    slave_path_ = name;
    termios t{};
    tcgetattr(slave_keep_, &t);
    cfmakeraw(&t);
    tcsetattr(slave_keep_, TCSANOW, &t);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    if (!symlink_path.empty()) {
        struct stat st {};
        if (lstat(symlink_path.c_str(), &st) == 0) {
            if (!S_ISLNK(st.st_mode))
                throw std::runtime_error("pty link " + symlink_path + " exists and is not a symlink");
            unlink(symlink_path.c_str());
        }
        if (symlink(slave_path_.c_str(), symlink_path.c_str()) != 0)
            throw std::runtime_error("cannot create pty link " + symlink_path + ": " + std::strerror(errno));
        symlink_path_ = symlink_path;
    }

    // Keep the firmware's bytes off simavr's console.
    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~AVR_UART_FLAG_STDIO;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);

    irq_ = avr_alloc_irq(&avr->irq_pool, 0, 2, kIrqNames);
    avr_irq_register_notify(irq_ + kIn, &UartPtyBridge::on_output, this);
    avr_irq_t* src = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT);
    avr_irq_t* dst = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_t* xon = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON);
    avr_irq_t* xoff = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF);
    avr_connect_irq(src, irq_ + kIn);
    avr_connect_irq(irq_ + kOut, dst);
    avr_irq_register_notify(xon, &UartPtyBridge::on_xon, this);
    avr_irq_register_notify(xoff, &UartPtyBridge::on_xoff, this);
    if (watch_open_) {
        close(slave_keep_);  // the port's settings stay with the pty while the master is open
        slave_keep_ = -1;
        slave_open_ = false;
    }
}

UartPtyBridge::~UartPtyBridge() {
    if (!symlink_path_.empty()) unlink(symlink_path_.c_str());
    if (master_ >= 0) close(master_);
    if (slave_keep_ >= 0) close(slave_keep_);
}

void UartPtyBridge::on_output(avr_irq_t*, uint32_t value, void* self) {
    auto* b = static_cast<UartPtyBridge*>(self);
    uint8_t c = static_cast<uint8_t>(value);
    if (b->stopped_ || !b->slave_open_) return;
    // The pty buffer (~4 KB) only fills if nobody reads: then the byte is lost, as on a wire.
    if (write(b->master_, &c, 1) == 1) ++b->to_host_;
}

void UartPtyBridge::on_xon(avr_irq_t*, uint32_t, void* self) {
    auto* b = static_cast<UartPtyBridge*>(self);
    b->xon_ = true;
    b->feed();
}

void UartPtyBridge::on_xoff(avr_irq_t*, uint32_t, void* self) { static_cast<UartPtyBridge*>(self)->xon_ = false; }

void UartPtyBridge::feed() {
    while (xon_ && !pending_.empty() && !stopped_) {
        uint8_t c = pending_.front();
        pending_.pop_front();
        ++from_host_;
        avr_raise_irq(irq_ + kOut, c);
        if (stop_after_ && from_host_ >= stop_after_) stopped_ = true;
    }
    if (stopped_) pending_.clear();
}

void UartPtyBridge::service() {
    if (watch_open_) {
        pollfd p{master_, POLLIN, 0};
        poll(&p, 1, 0);
        const bool open_now = !(p.revents & POLLHUP);
        if (open_now && !slave_open_) {
            slave_open_ = true;
            ++opens_;
            pending_.clear();
            if (on_open_) on_open_();
        } else if (!open_now && slave_open_) {
            slave_open_ = false;
            pending_.clear();
        }
    }
    uint8_t buf[256];
    for (;;) {
        ssize_t n = read(master_, buf, sizeof buf);
        if (n <= 0) break;
        pending_.insert(pending_.end(), buf, buf + n);
    }
    feed();
}

}  // namespace gl::hil
