// avrdude's output as it prints it: real avrdude 7.1 runs against the simulated board with the
// real ATmegaBOOT (transcripts/avrdude-7.1-*.txt), and avrdude 8.x's output written from its
// message formats (no "avrdude:" prefix, "Error:", no signature line when it matches).
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "flash/avrdude_log.h"

using namespace gl::flash;

namespace {

std::string transcript(const std::string& name) {
    std::ifstream in(std::string(GAITLAB_SOURCE_DIR) + "/tests/flash/transcripts/" + name);
    REQUIRE(in);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Fed in small pieces, as a pipe delivers it.
AvrdudeLog log_of(const std::string& text, size_t piece = 7) {
    AvrdudeLog log;
    for (size_t i = 0; i < text.size(); i += piece) log.feed(std::string_view(text).substr(i, piece));
    log.finish();
    return log;
}

const FlashTarget kUno{"/dev/ttyACM0", find_board("uno"), 115200, "avrdude"};
const FlashTarget kNanoOld{"/dev/ttyUSB0", find_board("nano-old"), 57600, "avrdude"};

RunEnd exited(int status) {
    RunEnd e;
    e.status = status;
    return e;
}

RunEnd stalled(double s) {
    RunEnd e;
    e.status = 128 + 15;
    e.limit = RunEnd::Limit::stall;
    e.limit_seconds = s;
    return e;
}

}  // namespace

TEST_CASE("a successful flash is recognised from avrdude 7.1's and 8.x's output alike") {
    for (const char* name : {"avrdude-7.1-ok.txt", "avrdude-8.0-ok.txt"}) {
        CAPTURE(name);
        const AvrdudeLog log = log_of(transcript(name));
        CHECK(log.reached());
        CHECK(log.write_percent() == 100);
        CHECK(log.verify_percent() == 100);
        CHECK(log.verified());
        CHECK(log.informative_lines().empty());  // the pty's TIOCMGET complaints are not errors
        const Verdict v = judge(log, exited(0), kUno);
        CHECK(v.ok);
    }
    // 7.x names the signature; 8.x prints none when it matches, and that is not a failure.
    CHECK(log_of(transcript("avrdude-7.1-ok.txt")).signature() == kAtmega328pSignature);
    CHECK_FALSE(log_of(transcript("avrdude-8.0-ok.txt")).signature());
}

TEST_CASE("a write that stops is reported with its percentage and the board-stopped-answering hint") {
    for (const char* name : {"avrdude-7.1-stall.txt", "avrdude-8.0-stall.txt"}) {
        CAPTURE(name);
        const AvrdudeLog log = log_of(transcript(name));
        CHECK(log.reached());
        CHECK(log.write_percent() == 39);
        CHECK_FALSE(log.verify_started());
        const Verdict v = judge(log, stalled(30), kNanoOld);
        CHECK_FALSE(v.ok);
        CHECK(v.what ==
              "the write stopped at 39 % (the bootloader had answered and the signature was right) "
              "(avrdude made no progress for 30 s and was stopped)");
        CHECK(v.hint.find("check its power and USB cable") != std::string::npos);
        CHECK(v.message().find("wrong port") == std::string::npos);
        CHECK(v.message().find("--baud") == std::string::npos);
        CHECK(v.quoted.find("programmer is not responding (x") != std::string::npos);
    }
}

TEST_CASE("a verification mismatch is reported with its address, not as a signature problem") {
    for (const char* name : {"avrdude-7.1-mismatch.txt", "avrdude-8.0-mismatch.txt"}) {
        CAPTURE(name);
        const AvrdudeLog log = log_of(transcript(name));
        REQUIRE(log.mismatch());
        CHECK(log.mismatch()->address == 0x7800);
        CHECK(log.mismatch()->device == 0x0c);
        CHECK(log.mismatch()->input == 0xe2);
        CHECK_FALSE(log.verified());
        const Verdict v = judge(log, exited(1), kNanoOld);
        CHECK_FALSE(v.ok);
        CHECK(v.what == "verification failed: at address 0x7800 the flash holds 0x0C where the image has 0xE2");
        CHECK(v.hint ==
              "that address is in the bootloader's section (--board nano-old leaves 30720 B): is --board right?");
        CHECK(v.message().find("signature") == std::string::npos);
        // The informative lines are quoted, not avrdude's sign-off.
        CHECK(v.quoted.find("device 0x0c != input 0xe2 at addr 0x7800 (error)") != std::string::npos);
        CHECK(v.quoted.find("Thank you") == std::string::npos);
    }
    // A mismatch inside the application flash is not blamed on --board.
    const AvrdudeLog low = log_of(
        "avrdude warning: verification mismatch\n        device 0xff != input 0x0c at addr 0x0100 (error)\n"
        "avrdude error: verification mismatch\n");
    CHECK(judge(low, exited(1), kNanoOld).hint.find("flash again") != std::string::npos);
}

TEST_CASE("a wrong chip is reported by its signature in 7.x and 8.x output") {
    for (const char* name : {"avrdude-7.1-badsig.txt", "avrdude-8.0-badsig.txt"}) {
        CAPTURE(name);
        const AvrdudeLog log = log_of(transcript(name));
        CHECK(log.signature() == 0x1E9516u);
        CHECK(log.signature_rejected());
        const Verdict v = judge(log, exited(1), kUno);
        CHECK(v.what == "the chip's signature is 1E 95 16, not an ATmega328P's (1E 95 0F)");
    }
}

TEST_CASE("no answer to the sync is reported as never reaching the bootloader, with port, baud and reset hints") {
    for (const char* name : {"avrdude-7.1-nosync.txt", "avrdude-8.0-nosync.txt"}) {
        CAPTURE(name);
        const AvrdudeLog log = log_of(transcript(name));
        CHECK_FALSE(log.reached());
        CHECK(log.sync_attempts() == 10);
        const Verdict v = judge(log, exited(1), kUno);
        CHECK(v.what == "avrdude never reached the bootloader");
        CHECK(v.hint.find("wrong port") != std::string::npos);
        CHECK(v.hint.find("57600") != std::string::npos);
        CHECK(v.hint.find("press reset") != std::string::npos);
        // Ten attempts quoted as the first two and the last two.
        CHECK(v.quoted.find("attempt 1 of 10") != std::string::npos);
        CHECK(v.quoted.find("attempt 5 of 10") == std::string::npos);
        CHECK(v.quoted.find(" | ... | ") != std::string::npos);
    }
}

TEST_CASE("a port that cannot be opened and avrdude missing are named as such") {
    const AvrdudeLog log = log_of(transcript("avrdude-7.1-noport.txt"));
    CHECK(log.port_failed());
    const Verdict v = judge(log, exited(1), kUno);
    CHECK(v.what == "avrdude cannot open the port /dev/ttyACM0");
    CHECK(v.quoted ==
          "avrdude OS error: cannot open port /dev/ttyNONE: No such file or directory | "
          "avrdude error: unable to open programmer arduino on port /dev/ttyNONE");

    const AvrdudeLog none = log_of("gaitlab: cannot run /usr/bin/avrdudeX: No such file or directory\n");
    CHECK(judge(none, exited(127), kUno).what == "cannot run avrdude");
}

TEST_CASE("success needs avrdude's exit status and its verification") {
    // Exit 0 without a verified flash (avrdude run with -V, say) is not a success.
    const AvrdudeLog unverified = log_of("Writing | ################################################## | 100% 3.30s\n");
    CHECK_FALSE(judge(unverified, exited(0), kUno).ok);
    // A verified flash whose run we had to stop is not a success either.
    const AvrdudeLog ok = log_of(transcript("avrdude-8.0-ok.txt"));
    RunEnd killed = stalled(30);
    killed.limit = RunEnd::Limit::total;
    CHECK_FALSE(judge(ok, killed, kUno).ok);
    CHECK_FALSE(judge(ok, exited(1), kUno).ok);
}

TEST_CASE("progress moves with each percent of the bars and stands still while avrdude repeats itself") {
    AvrdudeLog log;
    log.feed("avrdude: AVR device initialized and ready to accept instructions\n\nWriting | ");
    const uint64_t p0 = log.progress();
    log.feed("##########");
    CHECK(log.write_percent() == 20);
    const uint64_t p1 = log.progress();
    CHECK(p1 > p0);
    log.feed("---------------------------------------- | 20% 1.00s\n\navrdude error: programmer is not responding\n");
    log.feed("avrdude error: programmer is not responding\navrdude error: programmer is not responding\n");
    CHECK(log.progress() == p1);
    CHECK(log.informative_lines() == std::vector<std::string>{"avrdude error: programmer is not responding (x3)"});
}
