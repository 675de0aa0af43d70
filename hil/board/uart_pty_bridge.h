// Connects the simulated USART0 to a pseudo-terminal, so host programs open the board like a
// real serial port. Single-threaded (serviced from the simulation loop), unlike simavr's own
// uart_pty part, and with no fixed /tmp symlink, so several boards can run side by side.
// Bytes from the host are fed to the UART only while simavr signals XON (its receive FIFO has
// room); the UART then delivers them to the firmware at the baud rate.
//
// With watch_open the bridge keeps no slave descriptor of its own: the master then reports
// POLLHUP while no program has the port open, and on_open runs when that ends (a program opened
// the port), as the DTR line of an Uno's USB serial chip resets the board. The board's output
// is dropped while the port is closed, as that chip does. The state is polled once per service()
// call, so a close and a reopen within one period are seen as no change.
// With stop_after > 0 the board stops answering once that many bytes came from the host: later
// bytes in either direction are dropped.
#pragma once
#include <cstdint>
#include <deque>
#include <functional>
#include <string>

struct avr_t;
struct avr_irq_t;

namespace gl::hil {

class UartPtyBridge {
public:
    // symlink_path: optional stable name for the pty slave (replaced if it is a symlink).
    UartPtyBridge(avr_t* avr, const std::string& symlink_path, bool watch_open = false, uint64_t stop_after = 0);
    ~UartPtyBridge();
    UartPtyBridge(const UartPtyBridge&) = delete;
    UartPtyBridge& operator=(const UartPtyBridge&) = delete;

    const std::string& slave_path() const { return slave_path_; }
    void service();  // move bytes host -> board (call every ~1 ms)
    uint64_t bytes_to_host() const { return to_host_; }
    uint64_t bytes_from_host() const { return from_host_; }
    void on_open(std::function<void()> f) { on_open_ = std::move(f); }
    uint64_t opens() const { return opens_; }
    bool stopped() const { return stopped_; }

private:
    static void on_output(avr_irq_t*, uint32_t value, void* self);
    static void on_xon(avr_irq_t*, uint32_t, void* self);
    static void on_xoff(avr_irq_t*, uint32_t, void* self);
    void feed();

    avr_t* avr_;
    avr_irq_t* irq_ = nullptr;
    int master_ = -1;
    int slave_keep_ = -1;  // our own slave fd: the master never sees a hangup
    std::string slave_path_;
    std::string symlink_path_;
    std::deque<uint8_t> pending_;
    bool xon_ = true;
    uint64_t to_host_ = 0, from_host_ = 0;
    bool watch_open_ = false;
    bool slave_open_ = true;
    uint64_t opens_ = 0;
    std::function<void()> on_open_;
    uint64_t stop_after_ = 0;
    bool stopped_ = false;
};

}  // namespace gl::hil
