// LinkProbe (the fault handling's checks over the serial link) against the real firmware in
// gaitlab-emu: a board that goes away and comes back under another port name with a brown-out
// reset, the supply voltage from TELEMETRY, and the servos released.
#include <doctest/doctest.h>
#include <unistd.h>
#include <filesystem>
#include <thread>

#include "core/defaults.h"
#include "emu_robot.h"
#include "emu_process.h"
#include "rig/link_probe.h"
#include "rig/link_trial_robot.h"
#include "trainer/battery_monitor.h"

using namespace gl;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string scratch(const std::string& name) {
    fs::path p = fs::path(GAITLAB_BINARY_DIR) / "test_scratch" / ("probe-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

link::PortInfo usb_port(const std::string& path, const std::string& serial) {
    link::PortInfo p;
    p.path = path;
    p.transport = "usb";
    p.usb_vid = 0x2341;
    p.usb_pid = 0x0043;
    p.serial = serial;
    return p;
}

// Waits (wall clock: the emulator runs in real time) until pred() or the timeout.
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 3000ms) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (pred()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return pred();
}
}  // namespace

TEST_CASE("link probe: a board that comes back under another port is found by its USB serial, reset cause and all") {
    const std::string dir = scratch("refind");
    const std::string port0 = dir + "/ttyBOARD0", port1 = dir + "/ttyBOARD1";
    std::vector<link::PortInfo> ports{usb_port(port0, "EMU-1"), usb_port("/dev/ttyS0", "")};
    auto emu = std::make_unique<emu_test::EmuProcess>(std::vector<std::string>{"--symlink", port0});
    REQUIRE(emu->started());
    REQUIRE(!emu->read_line().empty());
    REQUIRE(eventually([&] { return fs::exists(port0); }));

    link::ClientOptions o;
    o.port = port0;
    o.hello_timeout = 2000ms;
    link::Client client(o);
    client.connect();
    rig::LinkTrialRobot robot(client, default_robot_config(), rig_test::no_settling());
    robot.upload_robot();
    rig::LinkProbeOptions po;
    po.list_ports = [&] { return ports; };
    rig::LinkProbe probe(client, robot, po);
    trainer::BoardCheck b = probe.check_board();
    REQUIRE(b.ok);
    CHECK_FALSE(b.reconnected);
    CHECK(b.identity.usb_serial == "EMU-1");
    CHECK(b.identity.reset_cause == "power_on");

    // The board goes away: unplugged, its port gone.
    CHECK(emu->stop() == 0);
    emu.reset();
    CHECK_FALSE(fs::exists(port0));
    b = probe.check_board();
    CHECK_FALSE(b.ok);
    CHECK(b.error.find("no board on " + port0 + " (gone) and none with USB serial EMU-1") == 0);

    // It comes back under another name after a brown-out.
    emu = std::make_unique<emu_test::EmuProcess>(
        std::vector<std::string>{"--symlink", port1, "--reset-cause", "brown_out"});
    REQUIRE(!emu->read_line().empty());
    REQUIRE(eventually([&] { return fs::exists(port1); }));
    ports = {usb_port("/dev/ttyS0", ""), usb_port(port1, "EMU-1")};
    b = probe.check_board();
    REQUIRE(b.ok);
    CHECK(b.reconnected);
    CHECK(b.port_changed);
    CHECK(b.identity.port == port1);
    CHECK(b.identity.reset_cause == "brown_out");
    CHECK(client.port() == port1);
    // The robot description went to the new board: a start pose is accepted.
    CHECK_NOTHROW(robot.hold_start_pose(0));
    CHECK(client.status().state == static_cast<uint8_t>(proto::DeviceState::holding_pose));
    probe.release_servos();
}

TEST_CASE("link probe: the supply voltage from TELEMETRY, and the servos released from a held pose") {
    rig_test::EmuRobot emu_robot({"--supply-v", "4.4"});
    link::Client& client = emu_robot.client;
    rig::LinkTrialRobot& robot = emu_robot.robot;
    robot.upload_robot();
    rig::LinkProbeOptions po;
    po.list_ports = [] { return std::vector<link::PortInfo>{}; };
    rig::LinkProbe probe(client, robot, po);

    robot.hold_start_pose(0);
    REQUIRE(eventually([&] {
        auto r = probe.battery();
        return r && r->servos_on;
    }));
    auto r = probe.battery();
    CHECK(r->bus_mv > 4000);
    CHECK(r->bus_mv <= 4400);

    probe.release_servos();
    CHECK(client.status().state == static_cast<uint8_t>(proto::DeviceState::idle));
    REQUIRE(eventually([&] {
        auto t = probe.battery();
        return t && !t->servos_on;
    }));
    auto rest = probe.battery();
    CHECK(rest->bus_mv >= r->bus_mv);  // no load, no sag
    CHECK(rest->bus_mv <= 4400);
    gl::config::FaultConfig cfg;
    trainer::BatteryMonitor m(cfg);
    auto low = m.check(rest);
    REQUIRE(low);
    CHECK(low->find("battery low: 4.") == 0);
}
