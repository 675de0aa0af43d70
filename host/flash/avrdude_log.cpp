#include "flash/avrdude_log.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace gl::flash {

namespace {

std::string lower(std::string_view s) {
    std::string o(s);
    for (char& c : o) c = char(std::tolower(static_cast<unsigned char>(c)));
    return o;
}

std::string_view trim_left(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
}

bool has(const std::string& s, std::string_view what) { return s.find(what) != std::string::npos; }

bool starts(const std::string& s, std::string_view what) { return s.rfind(what, 0) == 0; }

// "avrdude error: ..." (7.x) or "Error: ..." (8.x), likewise warnings and OS errors.
bool is_error_or_warning(const std::string& lc) {
    for (std::string_view p :
         {"avrdude error", "avrdude warning", "avrdude os error", "error:", "warning:", "os error:"})
        if (starts(lc, p)) return true;
    return false;
}

std::string hex(uint32_t v, int digits) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%0*X", digits, v);
    return b;
}

std::string sig_text(uint32_t s) {
    char b[16];
    std::snprintf(b, sizeof b, "%02X %02X %02X", (s >> 16) & 0xFF, (s >> 8) & 0xFF, s & 0xFF);
    return b;
}

}  // namespace

void AvrdudeLog::feed(std::string_view chunk) {
    text_.append(chunk);
    for (char c : chunk) {
        if (c == '\n' || c == '\r') {
            line(partial_, true);
            partial_.clear();
        } else {
            partial_ += c;
        }
    }
    if (!partial_.empty()) line(partial_, false);  // a progress bar grows on an open line
}

void AvrdudeLog::finish() {
    if (!partial_.empty()) line(partial_, true);
    partial_.clear();
}

void AvrdudeLog::bar(std::string_view l) {
    const bool writing = l.substr(0, 7) == "Writing";
    if (!writing && !write_started()) return;  // the reads before the write (signature, ...)
    const size_t open = l.find('|');
    const size_t close = l.find('|', open + 1);
    int pct = int(std::count(l.begin() + long(open),
                             close == std::string_view::npos ? l.end() : l.begin() + long(close), '#')) *
              2;
    if (close != std::string_view::npos) {
        unsigned v = 0;
        if (std::sscanf(std::string(l.substr(close + 1)).c_str(), " %u%%", &v) == 1) pct = int(v);
    }
    int& p = writing ? write_percent_ : verify_percent_;
    if (pct > p) {
        p = pct;
        ++progress_;
    }
    reached_ = true;
}

void AvrdudeLog::line(std::string_view raw, bool complete) {
    const std::string_view t = trim_left(raw);
    if (t.substr(0, 9) == "Writing |" || t.substr(0, 9) == "Reading |") {
        bar(t);
        if (complete) in_error_ = false;
        return;
    }
    if (!complete) return;
    const std::string lc = lower(t);
    if (lc.empty()) {
        in_error_ = false;
        return;
    }
    const bool was_reached = reached_;
    if (starts(lc, "gaitlab: cannot run ")) exec_failed_ = true;
    if (has(lc, "ready to accept instructions")) reached_ = true;
    const size_t sig = lc.find("device signature = ");
    if (sig != std::string::npos) {
        reached_ = true;
        std::string v = lc.substr(sig + 19);
        unsigned a = 0, b = 0, c = 0;
        const bool v7 = starts(v, "0x") && std::sscanf(v.c_str() + 2, "%2x%2x%2x", &a, &b, &c) == 3;  // 7.x: 0x1e950f
        if (v7 || std::sscanf(v.c_str(), "%2x %2x %2x", &a, &b, &c) == 3)                             // 8.x: 1E 95 0F
            signature_ = a << 16 | b << 8 | c;
    }
    if (has(lc, "expected signature for")) {
        reached_ = true;
        signature_rejected_ = true;
    }
    if (has(lc, "reading input file") || has(lc, "from input file") ||
        (starts(lc, "avrdude: writing ") && has(lc, "bytes flash")) ||
        (starts(lc, "writing ") && has(lc, "bytes to flash")))
        reached_ = true;  // avrdude reads the file and writes only after the handshake and signature
    if (has(lc, "bytes of flash verified")) {
        verified_ = true;
        ++progress_;
    }
    if (has(lc, "not in sync")) {
        ++sync_attempts_;
        ++progress_;
    }
    if (has(lc, "cannot open port") || has(lc, "can't open device")) port_failed_ = true;
    if ((has(lc, "from file") && has(lc, "failed")) ||
        (has(lc, "input file") && (has(lc, "can't") || has(lc, "cannot") || has(lc, "unable"))) ||
        has(lc, "invalid file format") || has(lc, "cannot determine file format"))
        file_failed_ = true;
    unsigned dev = 0, in = 0, addr = 0;
    const size_t d = lc.find("device 0x");
    if (d != std::string::npos &&
        std::sscanf(lc.c_str() + d, "device 0x%x != input 0x%x at addr 0x%x", &dev, &in, &addr) == 3 && !mismatch_)
        mismatch_ = VerifyMismatch{addr, dev, in};
    if (reached_ && !was_reached) ++progress_;

    const bool err = is_error_or_warning(lc);
    const bool continuation = in_error_ && (raw.front() == ' ' || raw.front() == '\t');
    if (has(lc, "ioctl(\"tiocm")) {  // DTR/RTS on a port without modem lines: harmless
        in_error_ = false;
        return;
    }
    if (err || continuation || exec_failed_) {
        const std::string s(t);
        auto it = std::find_if(informative_.begin(), informative_.end(), [&](const auto& e) { return e.first == s; });
        if (it != informative_.end()) ++it->second;
        else informative_.emplace_back(s, 1);
        in_error_ = true;
    } else {
        in_error_ = false;
    }
}

std::vector<std::string> AvrdudeLog::informative_lines() const {
    std::vector<std::string> out;
    for (const auto& [s, n] : informative_) out.push_back(n > 1 ? s + " (x" + std::to_string(n) + ")" : s);
    return out;
}

std::string Verdict::message() const {
    std::string m = what;
    if (!hint.empty()) m += "; " + hint;
    if (!quoted.empty()) m += " (avrdude: " + quoted + ")";
    return m;
}

Verdict judge(const AvrdudeLog& log, const RunEnd& end, const FlashTarget& t) {
    Verdict v;
    {
        // Quote the errors, at most five lines: the first two and the last two around a gap.
        std::vector<std::string> lines = log.informative_lines();
        if (lines.size() > 5) lines.erase(lines.begin() + 2, lines.end() - 2), lines.insert(lines.begin() + 2, "...");
        for (const std::string& l : lines) v.quoted += (v.quoted.empty() ? "" : " | ") + l;
    }
    const std::string board = t.board ? std::string(t.board->name) : std::string("?");
    const auto stopped_by_us = [&] {
        return end.limit == RunEnd::Limit::stall
                   ? "avrdude made no progress for " + std::to_string(int(end.limit_seconds + 0.5)) +
                         " s and was stopped"
                   : "avrdude was still running after the " + std::to_string(int(end.limit_seconds + 0.5)) +
                         " s limit and was stopped";
    };
    const std::string not_answering =
        "the board stopped answering: check its power and USB cable, and that nothing "
        "resets it (a shield on the reset line, a brown-out from the servos), then flash again";
    const std::string no_bootloader =
        "nothing answered the bootloader handshake on " + t.port + " at " + std::to_string(t.baud) +
        " baud: wrong port (gaitlab ports lists the boards), wrong baud (--board " + board + " talks " +
        std::to_string(t.baud) +
        "; the old Nano bootloader talks 57600, optiboot 115200: see --board), "
        "or the board did not reset into its bootloader (no auto-reset: press reset just as avrdude starts)";

    if (log.exec_failed()) {
        v.what = "cannot run " + t.avrdude;
        v.hint = "install avrdude (apt-get install avrdude) or name it with --avrdude PATH";
        return v;
    }
    const bool wrong_sig = log.signature_rejected() || (log.signature() && *log.signature() != kAtmega328pSignature);
    if (wrong_sig) {
        v.what = "the chip's signature is " +
                 (log.signature() ? sig_text(*log.signature()) : std::string("not readable")) +
                 ", not an ATmega328P's (" + sig_text(kAtmega328pSignature) + ")";
        v.hint = "this board's chip is not the robot's ATmega328P; flash the robot's board";
        return v;
    }
    if (end.limit == RunEnd::Limit::none && end.status == 0) {
        if (log.verified()) {
            v.ok = true;
            v.what = "written and verified";
            return v;
        }
        v.what = "avrdude finished without reporting the flash verified";
        v.hint = "run avrdude by hand to see what it did (was -V added?)";
        return v;
    }
    if (log.port_failed()) {
        v.what = "avrdude cannot open the port " + t.port;
        v.hint = "check the name (gaitlab ports lists the boards) and that you may use it (the dialout group)";
        return v;
    }
    if (log.file_failed()) {
        v.what = "avrdude cannot read the image";
        v.hint = "check the --hex file";
        return v;
    }
    if (log.mismatch()) {
        const VerifyMismatch& m = *log.mismatch();
        v.what = "verification failed: at address " + hex(m.address, 4) + " the flash holds " + hex(m.device, 2) +
                 " where the image has " + hex(m.input, 2);
        if (t.board && m.address >= t.board->app_bytes)
            v.hint = "that address is in the bootloader's section (--board " + board + " leaves " +
                     std::to_string(t.board->app_bytes) + " B): is --board right?";
        else
            v.hint =
                "the bootloader took the page but the flash reads back different: flash again; a mismatch that "
                "comes back at the same address points at worn flash";
        return v;
    }
    const std::string killed = end.limit != RunEnd::Limit::none ? " (" + stopped_by_us() + ")" : "";
    if (log.verify_started()) {
        v.what =
            "verification stopped at " + std::to_string(log.verify_percent()) + " % after the write completed" + killed;
        v.hint = not_answering;
        return v;
    }
    if (log.write_started()) {
        v.what = "the write stopped at " + std::to_string(log.write_percent()) +
                 " % (the bootloader had answered and the signature was right)" + killed;
        v.hint = not_answering;
        return v;
    }
    if (log.reached()) {
        v.what = "the bootloader answered, then stopped before the write" + killed;
        v.hint = not_answering;
        return v;
    }
    v.what = "avrdude never reached the bootloader" + killed;
    v.hint = no_bootloader;
    return v;
}

}  // namespace gl::flash
