#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "protocol/cobs.h"

using namespace gl::proto;
using Bytes = std::vector<uint8_t>;

namespace {

Bytes encode(const Bytes& in) {
    Bytes out(cobs_max_encoded(in.size()));
    const size_t n = cobs_encode(in.data(), in.size(), out.data(), out.size());
    REQUIRE(n > 0);
    out.resize(n);
    return out;
}

Bytes decode(const Bytes& in, size_t cap) {
    Bytes out(cap);
    const size_t n = cobs_decode(in.data(), in.size(), out.data(), out.size());
    out.resize(n);
    return out;
}

Bytes run(uint8_t first, size_t n) {  // first, first+1, ... skipping zero
    Bytes b;
    uint8_t v = first;
    for (size_t i = 0; i < n; ++i) {
        if (v == 0) v = 1;
        b.push_back(v++);
    }
    return b;
}

void check_round_trip(const Bytes& in) {
    const Bytes enc = encode(in);
    CHECK(enc.size() <= cobs_max_encoded(in.size()));
    for (uint8_t b : enc) REQUIRE(b != 0);
    if (!in.empty()) {
        CHECK(decode(enc, in.size()) == in);  // exact capacity is enough
    }
}

}  // namespace

TEST_CASE("COBS known vectors (Cheshire & Baker / Wikipedia examples)") {
    CHECK(encode({0x00}) == Bytes{0x01, 0x01});
    CHECK(encode({0x00, 0x00}) == Bytes{0x01, 0x01, 0x01});
    CHECK(encode({0x00, 0x11, 0x00}) == Bytes{0x01, 0x02, 0x11, 0x01});
    CHECK(encode({0x11, 0x22, 0x00, 0x33}) == Bytes{0x03, 0x11, 0x22, 0x02, 0x33});
    CHECK(encode({0x11, 0x22, 0x33, 0x44}) == Bytes{0x05, 0x11, 0x22, 0x33, 0x44});
    CHECK(encode({0x11, 0x00, 0x00, 0x00}) == Bytes{0x02, 0x11, 0x01, 0x01, 0x01});
    CHECK(encode({}) == Bytes{0x01});

    // 254 non-zero bytes: one full block, no trailing empty block.
    Bytes b254 = run(0x01, 254);
    Bytes e254 = encode(b254);
    REQUIRE(e254.size() == 255);
    CHECK(e254[0] == 0xFF);
    CHECK(Bytes(e254.begin() + 1, e254.end()) == b254);

    // 00 01 .. FE (255 bytes) -> 01 FF 01 .. FE
    Bytes b = {0x00};
    Bytes tail = run(0x01, 254);
    b.insert(b.end(), tail.begin(), tail.end());
    Bytes e = encode(b);
    REQUIRE(e.size() == 256);
    CHECK(e[0] == 0x01);
    CHECK(e[1] == 0xFF);
    CHECK(e[255] == 0xFE);

    // 01 .. FF (255 bytes) -> FF 01 .. FE 02 FF
    Bytes c = run(0x01, 255);
    Bytes ec = encode(c);
    REQUIRE(ec.size() == 257);
    CHECK(ec[0] == 0xFF);
    CHECK(ec[255] == 0x02);
    CHECK(ec[256] == 0xFF);
}

TEST_CASE("COBS round trips of non-zero runs around the 254-byte block size") {
    for (size_t n : {0u, 1u, 2u, 253u, 254u, 255u, 256u, 507u, 508u, 509u, 1000u}) {
        CAPTURE(n);
        check_round_trip(run(0x01, n));
        // Same run followed by a zero, and preceded by one.
        Bytes z = run(0x37, n);
        z.push_back(0);
        check_round_trip(z);
        z.insert(z.begin(), 0);
        check_round_trip(z);
    }
}

TEST_CASE("COBS round trips of all-zero inputs") {
    for (size_t n : {1u, 2u, 253u, 254u, 255u, 600u}) {
        CAPTURE(n);
        Bytes zeros(n, 0);
        const Bytes enc = encode(zeros);
        CHECK(enc.size() == n + 1);  // every zero becomes a 0x01 code, plus the final code
        check_round_trip(zeros);
    }
}

TEST_CASE("COBS round trips of random data with every length up to 600") {
    std::mt19937 rng(1234);
    for (size_t n = 0; n <= 600; ++n) {
        Bytes b(n);
        // Vary the density of zeros so that block lengths of every size occur.
        const unsigned zero_one_in = 1 + static_cast<unsigned>(n % 300);
        for (auto& x : b) x = (rng() % zero_one_in == 0) ? 0 : static_cast<uint8_t>(1 + rng() % 255);
        CAPTURE(n);
        check_round_trip(b);
    }
}

TEST_CASE("COBS encode refuses an output buffer that is too small") {
    for (size_t n : {0u, 1u, 10u, 254u, 255u}) {
        Bytes in = run(0x05, n);
        const size_t need = encode(in).size();
        Bytes out(need + 4, 0xAA);
        for (size_t cap = 0; cap < need; ++cap) {
            CAPTURE(n);
            CAPTURE(cap);
            CHECK(cobs_encode(in.data(), in.size(), out.data(), cap) == 0);
        }
        CHECK(cobs_encode(in.data(), in.size(), out.data(), need) == need);
    }
}

TEST_CASE("COBS decode rejects malformed input") {
    Bytes out(300);
    auto dec = [&](const Bytes& in, size_t cap) { return cobs_decode(in.data(), in.size(), out.data(), cap); };
    CHECK(dec({}, 300) == 0);                            // empty
    CHECK(dec({0x03, 0x11}, 300) == 0);                  // block runs past the end
    CHECK(dec({0x05, 0x11, 0x22, 0x33}, 300) == 0);      // ditto
    CHECK(dec({0x02, 0x11, 0x00}, 300) == 0);            // a zero inside the encoded data
    CHECK(dec({0x00}, 300) == 0);                        // a zero code
    CHECK(dec({0x03, 0x11, 0x22, 0x02, 0x33}, 4) == 4);  // exact capacity
    CHECK(dec({0x03, 0x11, 0x22, 0x02, 0x33}, 3) == 0);  // one byte short (the implied zero)
    CHECK(dec({0x03, 0x11, 0x22, 0x02, 0x33}, 1) == 0);
    // A trailing empty block after a full block is tolerated (non-canonical but unambiguous).
    Bytes full = {0xFF};
    Bytes r = run(0x01, 254);
    full.insert(full.end(), r.begin(), r.end());
    full.push_back(0x01);
    CHECK(decode(full, 300) == r);
}
