// The gaitlab-emu child's serial port as the tests use it: its pty (the child's first stdout
// line) opened raw, and the frames read from it.
#pragma once
#include <doctest/doctest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "emu_process.h"
#include "protocol/frame.h"
#include "pty_helpers.h"
#include "stepped_host.h"

namespace emu_test {

// Opens the started child's pty; path, when given, receives the pty's path.
inline int open_emu_port(EmuProcess& emu, std::string* path = nullptr) {
    REQUIRE_MESSAGE(emu.started(), "gaitlab-emu did not start");
    const std::string p = emu.read_line();
    REQUIRE_MESSAGE(p.rfind("/dev/pts/", 0) == 0, "gaitlab-emu's first line is not a pty path: '" << p << "'");
    const int fd = open_serial(p);
    REQUIRE_MESSAGE(fd >= 0, "cannot open gaitlab-emu's pty " << p);
    if (path) *path = p;
    return fd;
}

// A client on fd whose board time moves only while it waits, by stepping the --stepped child.
inline SteppedHost stepped_host(EmuProcess& emu, int fd, int read_timeout_ms = 20) {
    return SteppedHost([fd](const std::vector<uint8_t>& b) { write_all(fd, b); },
                       [fd, read_timeout_ms] { return read_available(fd, read_timeout_ms); },
                       [&emu](uint64_t us) { emu.step(us); });
}

// Every frame the board sent, in order of arrival.
struct FrameLog {
    gl::proto::FrameDecoder decoder;
    std::vector<gl::proto::Frame> frames;

    // Decodes what is waiting on fd, waiting at most timeout_ms for the first byte.
    void collect(int fd, int timeout_ms) {
        gl::proto::Frame f;
        for (uint8_t b : read_available(fd, timeout_ms))
            if (decoder.push(b, f) == gl::proto::FrameDecoder::Result::frame) frames.push_back(f);
    }
};

}  // namespace emu_test
