// The host's protocol client: the mirror of the firmware's command handler (Crazyflie's
// cflib in spirit). One command in flight at a time; each is retransmitted with the same seq
// until its ACK/NACK arrives (the firmware answers a repeat without re-running it). Device
// streams (TELEMETRY, TRIAL_DONE, EVENT, unsolicited HELLO = the board was reset) are
// collected by a reader thread.
#pragma once
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it under C++20
#include <boost/asio.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "link/link_driver.h"
#include "protocol/frame.h"
#include "protocol/messages.h"

namespace gl::link {

using namespace std::chrono_literals;

struct ClientOptions {
    std::string port;
    unsigned baud = 115200;
    std::chrono::milliseconds reply_timeout = 150ms;     // per attempt
    int attempts = 6;                                    // first try + retransmissions
    std::chrono::milliseconds hello_timeout = 4000ms;    // covers an Arduino auto-reset on open
    std::chrono::milliseconds keepalive_period = 150ms;  // PINGs keep the firmware failsafe quiet
    // Null: the serial port (or pty) at `port`, timed by the steady clock, read by an I/O thread,
    // PINGed by a keepalive thread. Set: the port is the driver's (the sim world in lock-step):
    // every timeout above is virtual time, the client's waits advance the driver, and the
    // keepalive PINGs go out from the driver's tick without waiting for their ACK. The driver
    // must outlive the client.
    LinkDriver* driver = nullptr;
    // The first command's seq; none: a random one, so a restarted host never collides with the
    // seq the firmware remembers from the previous host process (which would skip the command
    // as a repeat). A driven link to a board that starts with the host may fix it.
    std::optional<uint8_t> first_seq;
};

// The link failed: nothing answered, or the port went away.
class LinkError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The firmware refused a command; says which one, why, and which parameter.
class NackError : public std::runtime_error {
public:
    NackError(uint8_t acked_type, proto::NackCode code, uint8_t param);
    uint8_t acked_type;
    proto::NackCode code;
    uint8_t param;
};

// The firmware speaks another major protocol version.
class IncompatibleFirmware : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct LinkStats {
    uint64_t commands = 0;
    uint64_t retransmissions = 0;
    uint64_t timeouts = 0;
    uint64_t telemetry = 0;
    uint64_t resets_seen = 0;  // unsolicited HELLOs after connect
    proto::FrameDecoder::Stats rx{};
};

class Client {
public:
    explicit Client(ClientOptions opts);
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    // Opens the port and handshakes (HELLO, version check). Throws LinkError /
    // IncompatibleFirmware / std::runtime_error (port cannot be opened).
    proto::HelloBody connect();
    // Closes and connects again with back-off (attempts spaced 0.25 s, 0.5 s, ... up to 4 s).
    proto::HelloBody reconnect(int attempts = 6);
    void disconnect();
    bool connected() const;
    // The port the next connect() opens (a board found again under another name); the current
    // connection is not touched.
    void set_port(const std::string& port);
    std::string port() const;
    proto::HelloBody hello() const;

    // Sends a command and waits for its reply; returns the ACK body. Throws NackError on a
    // NACK and LinkError when no reply came after all attempts or the port is lost.
    std::vector<uint8_t> command(proto::Frame f);
    template <class Msg>
    std::vector<uint8_t> command(const Msg& m) {
        proto::Frame f;
        if (!proto::encode(m, f, 0)) throw std::invalid_argument("message does not fit a frame");
        return command(f);
    }
    std::vector<uint8_t> command_empty(uint8_t type);

    // Typed commands.
    void set_gait(const proto::GaitWire& g) { command(g); }
    void set_link_config(uint16_t failsafe_ms, uint16_t telemetry_ms);
    void hold_pose(const proto::HoldPoseWire& p) { command(p); }
    void start_trial(uint16_t cycles, int8_t direction);
    void stop() { command_empty(proto::kStop); }
    void clear_fault() { command_empty(proto::kClearFault); }
    // SET_STEERING (protocol 1.2): each side's stride scale in percent, -100..100 (std::invalid_argument
    // beyond, before anything is sent); LinkError when the device speaks an older minor.
    void set_steering(int8_t left_pct, int8_t right_pct);
    // LIMP (1.2): every servo pulse off from any state (a trial ends, TRIAL_DONE released). On a
    // 1.0/1.1 device: two STOPs, which leave it limp too (or in fault with its servos off).
    void limp();
    // The device's HELLO says it knows the commands of protocol 1.major.minor.
    bool speaks(uint8_t minor) const;
    proto::StatusWire status();
    std::optional<proto::TrialDoneWire> trial_result();  // nullopt when the board has none
    uint32_t ping();                                     // returns the board's uptime in ms

    // Device streams.
    std::optional<proto::TrialDoneWire> wait_trial_done(std::chrono::milliseconds timeout);
    void clear_trial_done();
    std::vector<proto::EventWire> take_events();
    std::optional<proto::TelemetryWire> last_telemetry() const;
    void on_telemetry(std::function<void(const proto::TelemetryWire&)> cb);
    uint64_t resets_seen() const;

    // While on, a background thread PINGs every keepalive_period (during trials).
    void set_keepalive(bool on);

    LinkStats stats() const;

private:
    void start_read();
    void on_bytes(const uint8_t* p, size_t n);
    void on_frame(const proto::Frame& f);
    void write_frame(const proto::Frame& f);
    void keepalive_loop();
    void keepalive_tick(double now_s);  // driven mode
    void fail(const std::string& why);
    double now_s() const;  // the steady clock, or the driver's virtual time
    void sleep(std::chrono::milliseconds d);
    // Waits (m_ held in l) until pred() or timeout: on cv_, or by running the driver.
    template <class Pred>
    bool wait(std::unique_lock<std::mutex>& l, std::chrono::milliseconds timeout, Pred pred);

    ClientOptions opts_;
    boost::asio::io_context io_;
    std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_;
    boost::asio::serial_port port_;
    std::thread io_thread_;
    uint8_t rx_buf_[512];
    proto::FrameDecoder decoder_;
    proto::Frame rx_frame_;

    mutable std::mutex m_;
    std::condition_variable cv_;
    std::mutex command_m_;  // one command in flight
    bool connected_ = false;
    std::string failure_;
    uint8_t next_seq_;
    std::optional<uint8_t> awaiting_seq_;
    std::optional<proto::Frame> reply_;
    std::optional<proto::HelloBody> hello_;
    std::deque<proto::TrialDoneWire> trial_done_;
    std::deque<proto::EventWire> events_;
    std::optional<proto::TelemetryWire> telemetry_;
    std::function<void(const proto::TelemetryWire&)> telemetry_cb_;
    LinkStats stats_;

    std::thread keepalive_thread_;
    bool keepalive_on_ = false;
    bool stopping_ = false;
    std::condition_variable keepalive_cv_;
    double next_keepalive_s_ = 0;  // driven mode
};

// "SET_GAIT refused: bad_parameter (psi2)" etc.
std::string describe_nack(uint8_t acked_type, proto::NackCode code, uint8_t param);

}  // namespace gl::link
