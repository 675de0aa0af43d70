// gaitlab flash --port PORT [--hex FILE] [--baud 115200|57600] [--avrdude PATH] [--no-wait]
//
// Flashes the robot firmware through the Arduino bootloader with avrdude (-c arduino: optiboot on
// the Uno and new Nanos at 115200 baud, the old Nano bootloader at 57600), then waits for the new
// firmware's HELLO. avrdude checks the device signature (ATmega328P: 1E 95 0F; no -F, so a wrong
// chip stops it) and verifies the flash after writing (no -V). The HEX file is checked first
// (record syntax, checksums, size) so a bad file fails here with its line number, not halfway
// through a flash. avrdude runs without a shell: the arguments go to execvp as they are.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.h"
#include "link/client.h"

namespace {

constexpr size_t kAtmega328pAppFlash = 32768 - 512;   // optiboot keeps the top 512 bytes

// Intel HEX check: every record well formed with a valid checksum, one end record, the data
// within the application flash. Returns the number of data bytes.
size_t check_hex(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read HEX file " + path);
    std::string line;
    size_t lineno = 0, bytes = 0, top = 0;
    uint32_t base = 0;
    bool end = false;
    auto fail = [&](const std::string& why) {
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + why);
    };
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (end) fail("data after the end-of-file record");
        if (line[0] != ':' || line.size() < 11 || (line.size() - 1) % 2) fail("not an Intel HEX record");
        std::vector<uint8_t> rec;
        for (size_t i = 1; i < line.size(); i += 2) {
            unsigned v = 0;
            if (std::sscanf(line.c_str() + i, "%2x", &v) != 1 || !isxdigit(line[i]) || !isxdigit(line[i + 1]))
                fail("bad hex digits");
            rec.push_back(static_cast<uint8_t>(v));
        }
        uint8_t sum = 0;
        for (uint8_t b : rec) sum = static_cast<uint8_t>(sum + b);
        if (sum != 0) fail("checksum mismatch");
        const size_t len = rec[0];
        if (rec.size() != len + 5) fail("length field says " + std::to_string(len) + " data bytes");
        const uint32_t addr = (uint32_t(rec[1]) << 8) | rec[2];
        switch (rec[3]) {
        case 0x00:
            bytes += len;
            top = std::max<size_t>(top, base + addr + len);
            break;
        case 0x01:
            end = true;
            break;
        case 0x02:
            base = ((uint32_t(rec[4]) << 8) | rec[5]) << 4;
            break;
        case 0x04:
            base = ((uint32_t(rec[4]) << 8) | rec[5]) << 16;
            break;
        case 0x03:
        case 0x05:
            break;   // start address records: ignored by the bootloader
        default:
            fail("unknown record type " + std::to_string(rec[3]));
        }
    }
    if (!end) throw std::runtime_error(path + ": no end-of-file record (truncated file?)");
    if (bytes == 0) throw std::runtime_error(path + ": no data records");
    if (top > kAtmega328pAppFlash)
        throw std::runtime_error(path + ": image reaches byte " + std::to_string(top) +
                                 ", beyond the ATmega328P's " + std::to_string(kAtmega328pAppFlash) +
                                 " bytes of application flash");
    return bytes;
}

struct RunResult {
    int status;
    std::string output;
};

// Runs argv[0] (found on PATH) with these exact arguments, collecting stdout + stderr.
RunResult run_program(const std::vector<std::string>& args) {
    int pipefd[2];
    if (pipe(pipefd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        dup2(pipefd[1], STDOUT_FILENO);
        dup2(pipefd[1], STDERR_FILENO);
        close(pipefd[0]);
        close(pipefd[1]);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        std::fprintf(stderr, "cannot run %s: %s\n", argv[0], std::strerror(errno));
        _exit(127);
    }
    close(pipefd[1]);
    RunResult r{0, ""};
    char buf[512];
    ssize_t n;
    while ((n = read(pipefd[0], buf, sizeof buf)) > 0) {
        r.output.append(buf, size_t(n));
        std::fwrite(buf, 1, size_t(n), stderr);   // avrdude's progress, as the user expects it
    }
    close(pipefd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    return r;
}

std::string last_lines(const std::string& s, size_t n) {
    std::vector<std::string> lines;
    size_t from = 0;
    while (from < s.size()) {
        size_t nl = s.find('\n', from);
        if (nl == std::string::npos) nl = s.size();
        if (nl > from) lines.push_back(s.substr(from, nl - from));
        from = nl + 1;
    }
    std::string out;
    for (size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) out += (out.empty() ? "" : " | ") + lines[i];
    return out;
}

struct FlashOptions {
    std::string port;
    std::string hex = std::string(GAITLAB_SOURCE_DIR) + "/build/avr/firmware/gaitlab_fw.hex";
    unsigned baud = 115200;
    std::string avrdude = "avrdude";
    bool no_wait = false;
    int hello_timeout_ms = 5000;
};

void flash(const FlashOptions& o) {
    if (o.baud != 115200 && o.baud != 57600)
        throw std::invalid_argument("--baud " + std::to_string(o.baud) +
                                    ": the Arduino bootloaders talk at 115200 (optiboot: Uno, new Nano) or "
                                    "57600 (old Nano bootloader)");
    const size_t bytes = check_hex(o.hex);
    std::fprintf(stderr, "gaitlab flash: %s (%zu bytes) -> %s at %u baud\n", o.hex.c_str(), bytes, o.port.c_str(), o.baud);
    // -D: the bootloader erases page by page itself (a chip erase is not available through it).
    const std::vector<std::string> args = {o.avrdude, "-p", "atmega328p", "-c", "arduino", "-P", o.port,
                                           "-b", std::to_string(o.baud), "-D", "-U", "flash:w:" + o.hex + ":i"};
    RunResult r = run_program(args);
    if (r.status != 0) {
        std::string hint;
        if (r.output.find("not in sync") != std::string::npos || r.output.find("not responding") != std::string::npos)
            hint = " (no bootloader answer: wrong port, or try --baud " + std::string(o.baud == 115200 ? "57600" : "115200") + ")";
        else if (r.output.find("signature") != std::string::npos)
            hint = " (device signature is not an ATmega328P's)";
        throw std::runtime_error("avrdude failed with status " + std::to_string(r.status) + hint + ": " +
                                 last_lines(r.output, 3));
    }
    if (r.output.find("0x1e950f") == std::string::npos)
        throw std::runtime_error("avrdude succeeded but did not report the ATmega328P signature 0x1e950f");
    if (r.output.find("verified") == std::string::npos)
        throw std::runtime_error("avrdude did not report a verified flash");
    std::fprintf(stderr, "gaitlab flash: written and verified; waiting for HELLO\n");
    if (o.no_wait) return;
    gl::link::ClientOptions co;
    co.port = o.port;
    co.hello_timeout = std::chrono::milliseconds(o.hello_timeout_ms);
    gl::link::Client client(co);
    gl::proto::HelloBody h = client.connect();
    std::printf("firmware running: protocol %u.%u, firmware %u.%u, robot %u, reset cause %s, boot %u%s\n",
                h.proto_major, h.proto_minor, h.fw_version >> 8, h.fw_version & 0xFF, h.robot_id,
                gl::proto::reset_cause_name(h.reset_cause), h.boot_counter,
                (h.flags & gl::proto::kHelloFlagCalibrationDefaults) ? " (calibration: defaults)" : "");
}

gl::cli::CommandRegistrar reg("flash", [](CLI::App& app) {
    auto o = std::make_shared<FlashOptions>();
    auto* sub = app.add_subcommand("flash", "flash the robot firmware through the Arduino bootloader (avrdude), then wait for HELLO");
    sub->add_option("--port", o->port, "serial port of the board (e.g. /dev/ttyACM0)")->required();
    sub->add_option("--hex", o->hex, "Intel HEX image (default: build/avr/firmware/gaitlab_fw.hex)");
    sub->add_option("--baud", o->baud, "bootloader baud rate: 115200 (optiboot, Uno) or 57600 (old Nano)");
    sub->add_option("--avrdude", o->avrdude, "avrdude program to run");
    sub->add_option("--hello-timeout-ms", o->hello_timeout_ms, "how long to wait for the new firmware's HELLO");
    sub->add_flag("--no-wait", o->no_wait, "do not wait for HELLO after flashing");
    sub->callback([o] { flash(*o); });
});

}  // namespace
