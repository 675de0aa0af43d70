#include <doctest/doctest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <vector>
#include <filesystem>
#include <thread>

#include "emu_process.h"
#include "link/client.h"
#include "protocol/version.h"

using namespace std::chrono_literals;
using gl::link::Client;
using gl::link::ClientOptions;

namespace {

struct Emu {
    explicit Emu(std::vector<std::string> args) : proc(std::move(args)) {
        REQUIRE(proc.started());
        path = proc.read_line();
        REQUIRE(!path.empty());
    }
    emu_test::EmuProcess proc;
    std::string path;
};

gl::proto::GaitWire fast_gait() {
    gl::proto::GaitWire g{};
    g.period_ms = 300;
    const uint16_t phase[5] = {0, 5000, 5000, 0, 0};
    for (int i = 0; i < 5; ++i) {
        g.phase[i] = phase[i];
        g.duty[i] = i < 4 ? 6000 : 0;
    }
    g.stride_cmm = 3000;
    return g;
}

std::string temp_path(const char* name) {
    return (std::filesystem::temp_directory_path() /
            (std::string("gaitlab-link-") + name + "-" + std::to_string(::getpid())))
        .string();
}

}  // namespace

TEST_CASE("link: handshake, a gait and a trial against the real firmware in gaitlab-emu") {
    Emu emu({});
    ClientOptions o;
    o.port = emu.path;
    Client c(o);
    gl::proto::HelloBody h = c.connect();
    CHECK(h.proto_major == gl::proto::kProtocolMajor);
    CHECK((h.capabilities & gl::proto::kCapEmulator) != 0);
    c.set_gait(fast_gait());
    c.set_keepalive(true);
    c.start_trial(2, 1);
    auto done = c.wait_trial_done(5s);
    c.set_keepalive(false);
    REQUIRE(done.has_value());
    CHECK(done->end_reason == static_cast<uint8_t>(gl::proto::EndReason::completed));
    CHECK(uint16_t(done->cycles_done) == 2);
    CHECK(uint32_t(done->duration_ms) >= 600);
    CHECK(uint32_t(done->duration_ms) <= 640);
    CHECK(int32_t(done->energy_uj) > 0);
    CHECK(c.stats().telemetry > 5);
    // The result can be fetched again (a lost TRIAL_DONE is recoverable).
    auto again = c.trial_result();
    REQUIRE(again.has_value());
    CHECK(uint32_t(again->duration_ms) == uint32_t(done->duration_ms));
}

TEST_CASE("link: commands survive a line that drops and corrupts bytes, each executed once") {
    // 0.5 % of the host->board bytes lost and 0.5 % corrupted: about one command in four is hit.
    Emu emu({"--line-drop", "0.005", "--line-corrupt", "0.005", "--seed", "5"});
    ClientOptions o;
    o.port = emu.path;
    o.attempts = 12;
    Client c(o);
    c.connect();
    for (int i = 0; i < 60; ++i) {
        gl::proto::GaitWire g = fast_gait();
        g.period_ms = static_cast<uint16_t>(300 + i);
        c.set_gait(g);
        auto body = c.command_empty(gl::proto::kGetGait);
        gl::proto::Reader r(body.data(), body.size());
        gl::proto::GaitWire got{};
        REQUIRE(gl::proto::read(r, got));
        CHECK(uint16_t(got.period_ms) == 300 + i);
    }
    auto st = c.stats();
    CHECK(st.retransmissions > 0);  // the faults really happened...
    CHECK(st.timeouts == 0);        // ...and every command got through
    // The firmware counted each frame it had to drop.
    CHECK(c.status().rx_frames_bad > 0);
}

TEST_CASE("link: a board reset is seen and the link reconnects after the port comes back") {
    std::string link = temp_path("port");
    std::string eeprom = temp_path("eeprom");
    std::filesystem::remove(eeprom);
    ClientOptions o;
    o.port = link;
    Client c(o);
    uint16_t first_boot = 0;
    {
        Emu emu({"--symlink", link, "--eeprom", eeprom});
        first_boot = c.connect().boot_counter;
        c.ping();
    }  // the board "loses power": the process dies, the pty disappears
    // The client's reader sees the port hang up (wall clock: the port is another process's).
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    while (c.connected() && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    CHECK_FALSE(c.connected());
    CHECK_THROWS_AS(c.ping(), gl::link::LinkError);
    Emu emu({"--symlink", link, "--eeprom", eeprom, "--reset-cause", "brown_out"});
    gl::proto::HelloBody h = c.reconnect();
    CHECK(uint16_t(h.boot_counter) == first_boot + 1);
    CHECK(h.reset_cause == static_cast<uint8_t>(gl::proto::ResetCause::brown_out));
    CHECK(c.ping() > 0);
    std::filesystem::remove(eeprom);
}

TEST_CASE("link: a port where nothing answers gives a clear error, not a hang") {
    int master = -1, slave = -1;
    char name[128];
    REQUIRE(openpty(&master, &slave, name, nullptr, nullptr) == 0);
    ClientOptions o;
    o.port = name;
    o.hello_timeout = 800ms;
    Client c(o);
    auto t0 = std::chrono::steady_clock::now();
    try {
        c.connect();
        FAIL("connect should have failed");
    } catch (const gl::link::LinkError& e) {
        std::string what = e.what();
        CHECK(what.find("no HELLO") != std::string::npos);
        CHECK(what.find(name) != std::string::npos);
    }
    CHECK(std::chrono::steady_clock::now() - t0 < 3s);
    ::close(master);
    ::close(slave);
}

TEST_CASE("link: a device speaking another major protocol version is refused plainly") {
    int master = -1, slave = -1;
    char name[128];
    REQUIRE(openpty(&master, &slave, name, nullptr, nullptr) == 0);
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    std::atomic<bool> stop{false};
    // A fake device: answers every HELLO_REQUEST with a HELLO of protocol 2.0.
    std::thread dev([&] {
        gl::proto::FrameDecoder dec;
        gl::proto::Frame f;
        uint8_t buf[256];
        fcntl(master, F_SETFL, O_NONBLOCK);
        while (!stop) {
            pollfd p{master, POLLIN, 0};
            if (::poll(&p, 1, 20) <= 0) continue;  // bounded, so that stop is seen
            ssize_t n = ::read(master, buf, sizeof buf);
            if (n <= 0) continue;
            for (ssize_t i = 0; i < n; ++i) {
                if (dec.push(buf[i], f) != gl::proto::FrameDecoder::Result::frame) continue;
                if (f.type != gl::proto::kHelloRequest) continue;
                gl::proto::HelloBody h{};
                h.proto_major = 2;
                h.proto_minor = 3;
                gl::proto::Frame r;
                gl::proto::encode_ack(h, r, f.seq);
                uint8_t out[gl::proto::kMaxEncodedFrame];
                size_t m = gl::proto::encode_frame(r, out, sizeof out);
                CHECK(::write(master, out, m) == static_cast<ssize_t>(m));
            }
        }
    });
    ClientOptions o;
    o.port = name;
    Client c(o);
    try {
        c.connect();
        FAIL("connect should have refused the device");
    } catch (const gl::link::IncompatibleFirmware& e) {
        std::string what = e.what();
        CHECK(what.find("2.3") != std::string::npos);
        CHECK(what.find("this host speaks 1.2") != std::string::npos);
    }
    stop = true;
    dev.join();
    ::close(master);
    ::close(slave);
}

TEST_CASE("link: on a protocol 1.1 device set_steering refuses plainly and limp() sends two STOPs") {
    int master = -1, slave = -1;
    char name[128];
    REQUIRE(openpty(&master, &slave, name, nullptr, nullptr) == 0);
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    std::atomic<bool> stop{false};
    std::mutex m;
    std::vector<uint8_t> received;  // the command types the device got, in order
    // A fake 1.1 device: HELLO 1.1, every other command ACKed.
    std::thread dev([&] {
        gl::proto::FrameDecoder dec;
        gl::proto::Frame f;
        uint8_t buf[256];
        fcntl(master, F_SETFL, O_NONBLOCK);
        while (!stop) {
            pollfd p{master, POLLIN, 0};
            if (::poll(&p, 1, 20) <= 0) continue;  // bounded, so that stop is seen
            ssize_t n = ::read(master, buf, sizeof buf);
            if (n <= 0) continue;
            for (ssize_t i = 0; i < n; ++i) {
                if (dec.push(buf[i], f) != gl::proto::FrameDecoder::Result::frame) continue;
                gl::proto::Frame r;
                if (f.type == gl::proto::kHelloRequest) {
                    gl::proto::HelloBody h{};
                    h.proto_major = 1;
                    h.proto_minor = 1;
                    gl::proto::encode_ack(h, r, f.seq);
                } else {
                    std::lock_guard<std::mutex> l(m);
                    received.push_back(f.type);
                    gl::proto::encode_ack(f.type, nullptr, 0, r, f.seq);
                }
                uint8_t out[gl::proto::kMaxEncodedFrame];
                size_t k = gl::proto::encode_frame(r, out, sizeof out);
                CHECK(::write(master, out, k) == static_cast<ssize_t>(k));
            }
        }
    });
    ClientOptions o;
    o.port = name;
    Client c(o);
    c.connect();
    CHECK_FALSE(c.speaks(2));
    try {
        c.set_steering(100, 50);
        FAIL("set_steering should have refused a 1.1 device");
    } catch (const gl::link::LinkError& e) {
        CHECK(std::string(e.what()).find("needs protocol 1.2, the device speaks 1.1") != std::string::npos);
    }
    c.limp();
    {
        std::lock_guard<std::mutex> l(m);
        CHECK(received == std::vector<uint8_t>{gl::proto::kStop, gl::proto::kStop});
    }
    stop = true;
    dev.join();
    ::close(master);
    ::close(slave);
}
