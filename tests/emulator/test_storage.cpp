// The EEPROM image file: blank on first use, persistent across emulator runs.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "file_storage.h"

using gl::emu::FileStorage;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& tag) {
    fs::path p = fs::temp_directory_path() / ("gaitlab_emu_" + tag + "_" + std::to_string(::getpid()) + ".eeprom");
    fs::remove(p);
    return p;
}
}  // namespace

TEST_CASE("EEPROM file: created blank, 1024 bytes of 0xFF") {
    const fs::path p = temp_file("blank");
    {
        FileStorage s(p.string());
        CHECK(s.size() == 1024);
        uint8_t buf[16];
        REQUIRE(s.read(1008, buf, 16));
        for (uint8_t b : buf) CHECK(b == 0xFF);
    }
    CHECK(fs::file_size(p) == 1024);
    std::ifstream in(p, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    CHECK(std::count(bytes.begin(), bytes.end(), static_cast<char>(0xFF)) == 1024);
    fs::remove(p);
}

TEST_CASE("EEPROM file: what one emulator run writes, the next one reads") {
    const fs::path p = temp_file("persist");
    const uint8_t record[5] = {0x47, 0x4C, 0x01, 0x00, 0x2A};
    {
        FileStorage s(p.string());
        REQUIRE(s.write(100, record, 5));
        REQUIRE(s.write(1023, record, 1));
        CHECK(s.total_writes() == 6);
        REQUIRE(s.write(100, record, 5));  // same values: no cell is rewritten
        CHECK(s.total_writes() == 6);
        CHECK(s.cell_writes(100) == 1);
    }
    {
        FileStorage s(p.string());
        uint8_t back[5] = {};
        REQUIRE(s.read(100, back, 5));
        CHECK(std::vector<uint8_t>(back, back + 5) == std::vector<uint8_t>(record, record + 5));
        uint8_t last = 0;
        REQUIRE(s.read(1023, &last, 1));
        CHECK(last == 0x47);
        REQUIRE(s.read(99, &last, 1));
        CHECK(last == 0xFF);
    }
    fs::remove(p);
}

TEST_CASE("EEPROM file: out of range accesses and foreign files are refused") {
    FileStorage mem;  // in memory
    uint8_t buf[8] = {};
    CHECK_FALSE(mem.read(1020, buf, 8));
    CHECK_FALSE(mem.write(1024, buf, 1));
    CHECK(mem.write(1016, buf, 8));
    CHECK(mem.path().empty());

    const fs::path p = temp_file("foreign");
    { std::ofstream(p) << "not an eeprom image"; }
    try {
        FileStorage s(p.string());
        FAIL("a 19-byte file was accepted as an EEPROM image");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CHECK(what.find(p.string()) != std::string::npos);
        CHECK(what.find("expected 1024") != std::string::npos);
    }
    fs::remove(p);
    CHECK_THROWS_AS(FileStorage("/nonexistent-dir/x.eeprom"), std::runtime_error);
}
