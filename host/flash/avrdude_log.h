// Reads avrdude's output (-c arduino, non-verbose, stderr not a terminal) as it arrives and tells
// how far the flash got: whether the bootloader answered, the write and verify progress bars,
// the signature, a verification mismatch, and the lines that say what went wrong. Knows the
// output of avrdude 7.x ("avrdude: device signature = 0x1e950f", "avrdude error: ...") and of
// 8.x (no "avrdude:" prefix, "Error: ...", and no signature line when the signature matches).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flash/boards.h"

namespace gl::flash {

constexpr uint32_t kAtmega328pSignature = 0x1E950F;

struct VerifyMismatch {
    uint32_t address;
    unsigned device;  // byte the chip holds
    unsigned input;   // byte the image has
};

class AvrdudeLog {
public:
    void feed(std::string_view chunk);  // any split: lines are assembled here
    void finish();                      // end of output: a last line without '\n' counts too

    bool reached() const { return reached_; }  // the bootloader answered
    int sync_attempts() const { return sync_attempts_; }
    bool write_started() const { return write_percent_ >= 0; }
    int write_percent() const { return write_percent_; }  // -1 before the write
    bool verify_started() const { return verify_percent_ >= 0; }
    int verify_percent() const { return verify_percent_; }
    bool verified() const { return verified_; }  // "N bytes of flash verified"
    std::optional<uint32_t> signature() const { return signature_; }
    bool signature_rejected() const { return signature_rejected_; }  // "expected signature for ..."
    const std::optional<VerifyMismatch>& mismatch() const { return mismatch_; }
    bool port_failed() const { return port_failed_; }  // the port could not be opened
    bool file_failed() const { return file_failed_; }  // avrdude could not read the image
    bool exec_failed() const { return exec_failed_; }  // avrdude itself could not be run
    // Bumped whenever the flash gets further (a sync attempt, the handshake, a percent of write
    // or verify, the end): a stall is this number not changing.
    uint64_t progress() const { return progress_; }
    // avrdude's errors and warnings with their indented continuation lines, repeats folded
    // ("... (x11)"); not its boilerplate (banner, "Thank you", harmless ioctl complaints).
    std::vector<std::string> informative_lines() const;
    const std::string& text() const { return text_; }

private:
    void line(std::string_view l, bool complete);
    void bar(std::string_view l);

    std::string text_, partial_;
    bool reached_ = false, verified_ = false, signature_rejected_ = false;
    bool port_failed_ = false, file_failed_ = false, exec_failed_ = false;
    int sync_attempts_ = 0, write_percent_ = -1, verify_percent_ = -1;
    std::optional<uint32_t> signature_;
    std::optional<VerifyMismatch> mismatch_;
    uint64_t progress_ = 0;
    bool in_error_ = false;  // the last complete line was an error or warning
    std::vector<std::pair<std::string, int>> informative_;
};

// How avrdude's run ended.
struct RunEnd {
    int status = 0;                                               // exit status (128 + signal when killed)
    enum class Limit { none, stall, total } limit = Limit::none;  // we stopped it
    double limit_seconds = 0;                                     // the limit that stopped it
    double seconds = 0;                                           // how long it ran
};

struct FlashTarget {
    std::string port;
    const Board* board = nullptr;
    unsigned baud = 0;
    std::string avrdude = "avrdude";
};

struct Verdict {
    bool ok = false;
    std::string what;             // what happened, e.g. "the write stopped at 38 %"
    std::string hint;             // what to check
    std::string quoted;           // avrdude's informative lines, " | " between them
    std::string message() const;  // what + "; " + hint + " (avrdude: ...)"
};

Verdict judge(const AvrdudeLog& log, const RunEnd& end, const FlashTarget& target);

}  // namespace gl::flash
