// steer_bench [--cycles N] [--gait NAME]... [--steer L,R]...
// Each named gait (host/config/named_gaits.h) at a few steering values (SET_STEERING left,right
// percent) through the whole sim world (the real firmware on the emulated board, the twin), one
// trial each from a standing start: the turn rate (degrees per gait cycle, counter-clockwise from
// above positive), the displacement per cycle, the path per cycle and the arc's radius, from the
// twin's ground truth. The figures a homing controller is built on (docs/simworld.md).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "config/named_gaits.h"
#include "core/wire_convert.h"
#include "simworld/steered_walk.h"
#include "trainer/genes.h"

using namespace gl;

int main(int argc, char** argv) {
    int cycles = 4;
    std::vector<std::string> gaits;
    std::vector<std::pair<int, int>> steers;
    for (int i = 1; i < argc; ++i) {
        const bool more = i + 1 < argc;
        if (!std::strcmp(argv[i], "--cycles") && more) {
            cycles = std::atoi(argv[++i]);
        } else if (!std::strcmp(argv[i], "--gait") && more) {
            gaits.push_back(argv[++i]);
        } else if (!std::strcmp(argv[i], "--steer") && more) {
            int l = 0, r = 0;
            if (std::sscanf(argv[++i], "%d,%d", &l, &r) != 2 || l < -100 || l > 100 || r < -100 || r > 100) {
                std::fprintf(stderr, "--steer %s: expected L,R with each in -100..100\n", argv[i]);
                return 2;
            }
            steers.push_back({l, r});
        } else {
            std::fprintf(stderr, "usage: steer_bench [--cycles N] [--gait NAME]... [--steer L,R]...\n");
            return 2;
        }
    }
    if (cycles < 1 || cycles > 100) {
        std::fprintf(stderr, "--cycles: 1..100\n");
        return 2;
    }
    if (gaits.empty())
        for (const auto& g : config::named_gaits()) gaits.emplace_back(g.name);
    if (steers.empty()) steers = {{100, 100}, {100, 40}, {100, 0}, {100, -100}, {-100, 100}};
    std::printf("%-14s %9s %12s %10s %10s %10s  %s\n", "gait", "steer", "deg/cycle", "mm/cycle", "path/cyc", "radius",
                "end");
    try {
        for (const std::string& name : gaits) {
            const config::NamedGait* ng = config::find_named_gait(name);
            if (!ng) {
                std::fprintf(stderr, "no named gait '%s'\n", name.c_str());
                return 2;
            }
            trainer::Genes genes;
            for (size_t k = 0; k < genes.v.size(); ++k) genes.v[k] = ng->genes[k];
            const proto::GaitWire g = gait_to_wire(trainer::to_firmware_gait(genes));
            for (const auto& [l, r] : steers) {
                const simworld::SteeredWalk w =
                    simworld::steered_walk(g, static_cast<int8_t>(l), static_cast<int8_t>(r), cycles);
                char steer[16];
                std::snprintf(steer, sizeof steer, "%d/%d", l, r);
                std::printf("%-14s %9s %12.1f %10.1f %10.1f %10.0f  %s%s\n", name.c_str(), steer, w.deg_per_cycle(),
                            w.mm_per_cycle(), w.path_mm / cycles, w.radius_mm, w.end_reason.c_str(),
                            w.fell ? " (fell)" : "");
                std::fflush(stdout);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "steer_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
