#include "link/client.h"

#include <future>
#include <random>

#include "link/serial_stream.h"
#include "protocol/version.h"

namespace gl::link {

namespace asio = boost::asio;

std::string describe_nack(uint8_t acked_type, proto::NackCode code, uint8_t param) {
    std::string s =
        std::string(proto::type_name(acked_type)) + " refused: " + proto::nack_name(static_cast<uint8_t>(code));
    if (param != proto::kParamNone) {
        // Gene indices name themselves; other commands use field / leg indices.
        if (acked_type == proto::kSetGait || acked_type == proto::kStartTrial)
            s += std::string(" (") + proto::param_name(param) + ")";
        else if (acked_type == proto::kSetSteering && param < 2) s += param == 0 ? " (left_pct)" : " (right_pct)";
        else s += " (field " + std::to_string(param) + ")";
    }
    return s;
}

NackError::NackError(uint8_t t, proto::NackCode c, uint8_t p)
    : std::runtime_error(describe_nack(t, c, p)), acked_type(t), code(c), param(p) {}

Client::Client(ClientOptions opts) : opts_(std::move(opts)), work_(asio::make_work_guard(io_)), port_(io_) {
    next_seq_ = opts_.first_seq ? *opts_.first_seq : static_cast<uint8_t>(std::random_device{}());
    if (opts_.driver) {
        opts_.driver->on_tick([this](double t) { keepalive_tick(t); });
        return;
    }
    io_thread_ = std::thread([this] { io_.run(); });
    keepalive_thread_ = std::thread([this] { keepalive_loop(); });
}

double Client::now_s() const {
    if (opts_.driver) return opts_.driver->now_s();
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Client::sleep(std::chrono::milliseconds d) {
    if (opts_.driver) opts_.driver->run_until(opts_.driver->now_s() + d.count() * 1e-3, {});
    else std::this_thread::sleep_for(d);
}

template <class Pred>
bool Client::wait(std::unique_lock<std::mutex>& l, std::chrono::milliseconds timeout, Pred pred) {
    if (!opts_.driver) return cv_.wait_for(l, timeout, pred);
    if (pred()) return true;
    const double deadline = opts_.driver->now_s() + timeout.count() * 1e-3;
    l.unlock();
    opts_.driver->run_until(deadline, [&] {
        std::lock_guard<std::mutex> g(m_);
        return pred();
    });
    l.lock();
    return pred();
}

Client::~Client() {
    {
        std::lock_guard<std::mutex> l(m_);
        stopping_ = true;
    }
    keepalive_cv_.notify_all();
    if (keepalive_thread_.joinable()) keepalive_thread_.join();
    disconnect();
    if (opts_.driver) opts_.driver->on_tick(nullptr);
    work_.reset();
    io_.stop();
    if (io_thread_.joinable()) io_thread_.join();
}

proto::HelloBody Client::connect() {
    disconnect();
    decoder_.reset();
    if (opts_.driver)
        opts_.driver->open(
            opts_.port, [this](const uint8_t* p, size_t n) { on_bytes(p, n); },
            [this](const std::string& why) { fail(why); });
    else open_serial(port_, opts_.port, opts_.baud);
    {
        std::lock_guard<std::mutex> l(m_);
        connected_ = true;
        failure_.clear();
        hello_.reset();
        trial_done_.clear();
        events_.clear();
        telemetry_.reset();
    }
    if (!opts_.driver) asio::post(io_, [this] { start_read(); });

    const double deadline = now_s() + opts_.hello_timeout.count() * 1e-3;
    std::optional<proto::HelloBody> got;
    std::string last_error;
    while (!got && now_s() < deadline) {
        try {
            std::vector<uint8_t> body = command_empty(proto::kHelloRequest);
            proto::Reader r(body.data(), body.size());
            proto::HelloBody h;
            if (!proto::read(r, h) || !r.at_end()) throw LinkError("malformed HELLO from " + opts_.port);
            got = h;
        } catch (const LinkError& e) {
            last_error = e.what();
            if (!connected()) throw;
        }
    }
    if (!got) {
        disconnect();
        throw LinkError("no HELLO from " + opts_.port + " within " + std::to_string(opts_.hello_timeout.count()) +
                        " ms: is a board running gaitlab firmware on this port? (" + last_error + ")");
    }
    if (!proto::version_compatible(got->proto_major)) {
        disconnect();
        throw IncompatibleFirmware(
            "the firmware on " + opts_.port + " speaks protocol " + std::to_string(got->proto_major) + "." +
            std::to_string(got->proto_minor) + " but this host speaks " + std::to_string(proto::kProtocolMajor) + "." +
            std::to_string(proto::kProtocolMinor) + ": flash matching firmware (gaitlab flash) or update the host");
    }
    std::lock_guard<std::mutex> l(m_);
    hello_ = got;
    return *got;
}

proto::HelloBody Client::reconnect(int attempts) {
    auto delay = 250ms;
    std::string last;
    for (int i = 0; i < attempts; ++i) {
        try {
            return connect();
        } catch (const IncompatibleFirmware&) {
            throw;
        } catch (const std::exception& e) {
            last = e.what();
        }
        sleep(delay);
        delay = std::min<std::chrono::milliseconds>(delay * 2, 4000ms);
    }
    throw LinkError("could not reconnect to " + opts_.port + " after " + std::to_string(attempts) +
                    " attempts: " + last);
}

void Client::disconnect() {
    {
        std::lock_guard<std::mutex> l(m_);
        connected_ = false;
    }
    cv_.notify_all();
    if (opts_.driver) {
        opts_.driver->close();
        return;
    }
    std::promise<void> done;
    auto fut = done.get_future();
    asio::post(io_, [this, &done] {
        boost::system::error_code ec;
        if (port_.is_open()) {
            port_.cancel(ec);
            port_.close(ec);
        }
        done.set_value();
    });
    fut.wait();
}

void Client::set_port(const std::string& port) {
    std::lock_guard<std::mutex> one(command_m_);
    std::lock_guard<std::mutex> l(m_);
    opts_.port = port;
}

std::string Client::port() const {
    std::lock_guard<std::mutex> l(m_);
    return opts_.port;
}

bool Client::connected() const {
    std::lock_guard<std::mutex> l(m_);
    return connected_;
}

proto::HelloBody Client::hello() const {
    std::lock_guard<std::mutex> l(m_);
    if (!hello_) throw LinkError("not connected");
    return *hello_;
}

void Client::fail(const std::string& why) {
    {
        std::lock_guard<std::mutex> l(m_);
        connected_ = false;
        failure_ = why;
    }
    cv_.notify_all();
}

void Client::start_read() {
    port_.async_read_some(asio::buffer(rx_buf_), [this](const boost::system::error_code& ec, size_t n) {
        if (ec) {
            if (ec != asio::error::operation_aborted) fail("serial port " + opts_.port + ": " + ec.message());
            return;
        }
        on_bytes(rx_buf_, n);
        start_read();
    });
}

void Client::on_bytes(const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (decoder_.push(p[i], rx_frame_) == proto::FrameDecoder::Result::frame) on_frame(rx_frame_);
    std::lock_guard<std::mutex> l(m_);
    stats_.rx = decoder_.stats();
}

void Client::on_frame(const proto::Frame& f) {
    std::function<void(const proto::TelemetryWire&)> cb;
    proto::TelemetryWire tel;
    {
        std::lock_guard<std::mutex> l(m_);
        switch (f.type) {
        case proto::kAck:
        case proto::kNack:
            if (awaiting_seq_ && f.seq == *awaiting_seq_) reply_ = f;
            break;
        case proto::kHello: {
            proto::HelloBody h;
            if (proto::decode(f, h)) {
                if (hello_) ++stats_.resets_seen;  // after the handshake: the board rebooted
                hello_ = h;
            }
            break;
        }
        case proto::kTelemetry:
            if (proto::decode(f, tel)) {
                telemetry_ = tel;
                ++stats_.telemetry;
                cb = telemetry_cb_;
            }
            break;
        case proto::kTrialDone: {
            proto::TrialDoneWire d;
            if (proto::decode(f, d)) trial_done_.push_back(d);
            break;
        }
        case proto::kEvent: {
            proto::EventWire e;
            if (proto::decode(f, e)) events_.push_back(e);
            break;
        }
        default: break;
        }
    }
    cv_.notify_all();
    if (cb) cb(tel);
}

void Client::write_frame(const proto::Frame& f) {
    auto bytes = std::make_shared<std::vector<uint8_t>>(proto::kMaxEncodedFrame + 1);
    (*bytes)[0] = 0x00;  // flushes any partial garbage at the receiver
    size_t n = proto::encode_frame(f, bytes->data() + 1, bytes->size() - 1);
    if (n == 0) throw std::invalid_argument("frame too long to encode");
    bytes->resize(n + 1);
    if (opts_.driver) {
        if (!opts_.driver->write(bytes->data(), bytes->size())) fail("port " + port() + " is gone");
        return;
    }
    asio::post(io_, [this, bytes] {
        if (!port_.is_open()) return;
        boost::system::error_code ec;
        asio::write(port_, asio::buffer(*bytes), ec);
        if (ec) fail("serial port " + opts_.port + " write: " + ec.message());
    });
}

std::vector<uint8_t> Client::command(proto::Frame f) {
    std::lock_guard<std::mutex> one(command_m_);
    std::unique_lock<std::mutex> l(m_);
    if (!connected_) throw LinkError("not connected to " + opts_.port + (failure_.empty() ? "" : ": " + failure_));
    f.seq = next_seq_++;
    ++stats_.commands;
    for (int attempt = 0; attempt < opts_.attempts; ++attempt) {
        awaiting_seq_ = f.seq;
        reply_.reset();
        if (attempt > 0) ++stats_.retransmissions;
        l.unlock();
        write_frame(f);
        l.lock();
        wait(l, opts_.reply_timeout, [&] { return reply_.has_value() || !connected_; });
        if (reply_) {
            proto::Frame r = *reply_;
            awaiting_seq_.reset();
            reply_.reset();
            if (r.type == proto::kNack) {
                proto::NackWire n;
                if (!proto::decode(r, n)) throw LinkError("malformed NACK from " + opts_.port);
                throw NackError(n.acked_type, static_cast<proto::NackCode>(n.code), n.param_index);
            }
            uint8_t acked;
            const uint8_t* body;
            uint8_t len;
            if (!proto::decode_ack(r, acked, body, len) || acked != f.type)
                throw LinkError(std::string("unexpected reply to ") + proto::type_name(f.type));
            return std::vector<uint8_t>(body, body + len);
        }
        if (!connected_) {
            awaiting_seq_.reset();
            throw LinkError("lost " + opts_.port + " during " + proto::type_name(f.type) +
                            (failure_.empty() ? "" : ": " + failure_));
        }
    }
    awaiting_seq_.reset();
    ++stats_.timeouts;
    throw LinkError(std::string("no reply from ") + opts_.port + " to " + proto::type_name(f.type) + " after " +
                    std::to_string(opts_.attempts) + " attempts");
}

std::vector<uint8_t> Client::command_empty(uint8_t type) {
    proto::Frame f;
    proto::encode_empty(type, f, 0);
    return command(f);
}

void Client::set_link_config(uint16_t failsafe_ms, uint16_t telemetry_ms) {
    command(proto::LinkConfigWire{failsafe_ms, telemetry_ms});
}

void Client::start_trial(uint16_t cycles, int8_t direction) { command(proto::StartTrialWire{cycles, direction}); }

bool Client::speaks(uint8_t minor) const {
    const proto::HelloBody h = hello();
    return h.proto_major == proto::kProtocolMajor && h.proto_minor >= minor;
}

void Client::set_steering(int8_t left_pct, int8_t right_pct) {
    for (int8_t v : {left_pct, right_pct})
        if (v < -proto::kSteeringMaxPct || v > proto::kSteeringMaxPct)
            throw std::invalid_argument("steering " + std::to_string(left_pct) + "/" + std::to_string(right_pct) +
                                        " %: each side's scale must be within -100..100");
    if (!speaks(2)) {
        const proto::HelloBody h = hello();
        throw LinkError("SET_STEERING needs protocol 1.2, the device speaks " + std::to_string(h.proto_major) + "." +
                        std::to_string(h.proto_minor) + ": flash matching firmware (gaitlab flash)");
    }
    command(proto::SteeringWire{left_pct, right_pct});
}

void Client::limp() {
    if (speaks(2)) {
        command_empty(proto::kLimp);
        return;
    }
    command_empty(proto::kStop);  // a trial ends into the standing pose, a held pose is released
    command_empty(proto::kStop);  // the standing pose is released
}

namespace {
template <class T>
T parse_body(const std::vector<uint8_t>& body, const char* what) {
    proto::Reader r(body.data(), body.size());
    T x;
    if (!proto::read(r, x) || !r.at_end()) throw LinkError(std::string("malformed ") + what + " reply");
    return x;
}
}  // namespace

proto::StatusWire Client::status() {
    return parse_body<proto::StatusWire>(command_empty(proto::kGetStatus), "GET_STATUS");
}

std::optional<proto::TrialDoneWire> Client::trial_result() {
    try {
        return parse_body<proto::TrialDoneWire>(command_empty(proto::kGetTrialResult), "GET_TRIAL_RESULT");
    } catch (const NackError& e) {
        if (e.code == proto::NackCode::no_result) return std::nullopt;
        throw;
    }
}

uint32_t Client::ping() {
    proto::PingWire p{};
    p.len = 0;
    auto body = command(p);
    return parse_body<proto::PingAckWire>(body, "PING").uptime_ms;
}

std::optional<proto::TrialDoneWire> Client::wait_trial_done(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> l(m_);
    wait(l, timeout, [&] { return !trial_done_.empty() || !connected_; });
    if (trial_done_.empty()) return std::nullopt;
    auto d = trial_done_.front();
    trial_done_.pop_front();
    return d;
}

void Client::clear_trial_done() {
    std::lock_guard<std::mutex> l(m_);
    trial_done_.clear();
}

std::vector<proto::EventWire> Client::take_events() {
    std::lock_guard<std::mutex> l(m_);
    std::vector<proto::EventWire> v(events_.begin(), events_.end());
    events_.clear();
    return v;
}

std::optional<proto::TelemetryWire> Client::last_telemetry() const {
    std::lock_guard<std::mutex> l(m_);
    return telemetry_;
}

void Client::on_telemetry(std::function<void(const proto::TelemetryWire&)> cb) {
    std::lock_guard<std::mutex> l(m_);
    telemetry_cb_ = std::move(cb);
}

uint64_t Client::resets_seen() const {
    std::lock_guard<std::mutex> l(m_);
    return stats_.resets_seen;
}

void Client::set_keepalive(bool on) {
    {
        std::lock_guard<std::mutex> l(m_);
        keepalive_on_ = on;
    }
    keepalive_cv_.notify_all();
}

void Client::keepalive_loop() {
    std::unique_lock<std::mutex> l(m_);
    while (!stopping_) {
        keepalive_cv_.wait_for(l, opts_.keepalive_period, [&] { return stopping_; });
        if (stopping_) break;
        if (!keepalive_on_ || !connected_) continue;
        l.unlock();
        try {
            ping();
        } catch (const std::exception&) {
            // A lost PING is the trial runner's business (it sees the failsafe or the lost link).
        }
        l.lock();
    }
}

void Client::keepalive_tick(double t) {
    proto::Frame f;
    {
        std::lock_guard<std::mutex> l(m_);
        if (t < next_keepalive_s_) return;
        next_keepalive_s_ = t + opts_.keepalive_period.count() * 1e-3;
        // A command in flight is traffic enough; its ACK wait owns the seq.
        if (!keepalive_on_ || !connected_ || awaiting_seq_) return;
        proto::PingWire p{};
        p.len = 0;
        if (!proto::encode(p, f, next_seq_++)) return;
    }
    write_frame(f);
}

LinkStats Client::stats() const {
    std::lock_guard<std::mutex> l(m_);
    return stats_;
}

}  // namespace gl::link
