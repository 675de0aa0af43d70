// A pseudo-terminal standing in for the board's USB serial port. The master side is ours
// (non-blocking, raw); the host opens the slave path like any serial device.
//
// Two details make it behave like a real port that stays plugged in:
//  - we keep a slave fd open ourselves, so the master never sees EIO/hangup when the host
//    closes the port, and the host can close and reopen it at will;
//  - we count the host's opens and closes of the slave (inotify on the device node) and, while
//    nobody listens, drain what the board sends so a reopening host does not read a stale
//    backlog (on real hardware those bytes are simply lost on the wire).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "byte_transport.h"

namespace gl::emu {

class PseudoTerminal final : public ByteTransport {
public:
    // Creates the pty; with a non-empty symlink_path also makes that symlink to the slave
    // (replacing an existing symlink there, refusing to replace any other file).
    explicit PseudoTerminal(const std::string& symlink_path = "");
    ~PseudoTerminal() override;
    PseudoTerminal(const PseudoTerminal&) = delete;
    PseudoTerminal& operator=(const PseudoTerminal&) = delete;

    // Makes (or replaces, as the constructor does) the symlink to the slave; the destructor
    // removes it.
    void set_symlink(const std::string& symlink_path);

    const std::string& slave_path() const { return slave_path_; }
    const std::string& symlink_path() const { return symlink_path_; }
    int master_fd() const { return master_; }
    // Opens of the slave by others minus their closes (as last seen by service()).
    int listeners() const { return listeners_; }
    uint64_t drained_bytes() const { return drained_; }

    size_t read_some(uint8_t* buf, size_t max) override;
    size_t write_some(const uint8_t* buf, size_t n) override;
    void service() override;

private:
    int master_ = -1;
    int own_slave_ = -1;
    int inotify_ = -1;
    int listeners_ = 0;
    uint64_t drained_ = 0;
    std::string slave_path_;
    std::string symlink_path_;
};

}  // namespace gl::emu
