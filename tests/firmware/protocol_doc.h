// docs/protocol.md's command x state table (section 3.4), read from the document itself, so that
// the tests that walk it check the firmware against what a client reads.
#pragma once
#include <doctest/doctest.h>

#include <array>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "protocol/messages.h"

namespace gl::test {

struct StateRule {
    uint8_t type;
    bool without_gait;  // the row "START_TRIAL without a valid gait"
    // Per DeviceState (idle, holding_pose, running_trial, fault): the NACK code the state check
    // gives, or none when the state lets the command run ("executed").
    std::array<std::optional<uint8_t>, 4> refused;
};

inline std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t`");
    const size_t b = s.find_last_not_of(" \t`");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

inline std::vector<StateRule> read_state_table() {
    const std::string path = std::string(GAITLAB_SOURCE_DIR) + "/docs/protocol.md";
    std::ifstream in(path);
    REQUIRE_MESSAGE(in.good(), "cannot read " << path);
    const std::string header = "| command | idle | holding_pose | running_trial | fault |";
    std::string line;
    while (std::getline(in, line) && line != header) {
    }
    REQUIRE_MESSAGE(line == header, path << " has no line '" << header << "'");
    std::getline(in, line);  // |---|...
    std::vector<StateRule> rules;
    while (std::getline(in, line) && !line.empty() && line[0] == '|') {
        std::vector<std::string> cells;
        std::stringstream ss(line.substr(1));
        std::string cell;
        while (std::getline(ss, cell, '|')) cells.push_back(trim(cell));
        REQUIRE_MESSAGE(cells.size() == 5, "state table row '" << line << "' has not 5 cells");
        StateRule r{};
        std::string name = cells[0];
        const std::string no_gait = " without a valid gait";
        if (name.size() > no_gait.size() && name.compare(name.size() - no_gait.size(), no_gait.size(), no_gait) == 0) {
            r.without_gait = true;
            name.resize(name.size() - no_gait.size());
        }
        bool found = false;
        for (uint8_t t : proto::kCommandTypes)
            if (name == proto::type_name(t)) {
                r.type = t;
                found = true;
            }
        REQUIRE_MESSAGE(found, "state table row '" << line << "': '" << name << "' is no command");
        for (int s = 0; s < 4; ++s) {
            const std::string& c = cells[1 + s];
            if (c == "executed") continue;
            bool known = false;
            for (uint8_t code = 1; code <= 8; ++code)
                if (c == proto::nack_name(code)) {
                    r.refused[s] = code;
                    known = true;
                }
            REQUIRE_MESSAGE(known,
                            "state table row '" << line << "': cell '" << c << "' is neither executed nor a NACK code");
        }
        rules.push_back(r);
    }
    return rules;
}

}  // namespace gl::test
