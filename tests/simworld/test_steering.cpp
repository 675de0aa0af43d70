// SET_STEERING in the sim world (the real firmware on the emulated board driving the twin): the
// named gait "trot" (of the named gaits the one that turns in place best, bench/simworld/
// steer_bench, and walks straight) turns in place with its sides reversed and walks a curve with
// one side shortened, measured on the twin's ground truth.
#include <doctest/doctest.h>

#include <cmath>

#include "config/named_gaits.h"
#include "core/wire_convert.h"
#include "simworld/steered_walk.h"
#include "trainer/genes.h"

using namespace gl;

namespace {
constexpr int kCycles = 6;

proto::GaitWire named(const char* name) {
    const config::NamedGait* ng = config::find_named_gait(name);
    REQUIRE(ng != nullptr);
    trainer::Genes genes;
    for (size_t k = 0; k < genes.v.size(); ++k) genes.v[k] = ng->genes[k];
    return gait_to_wire(trainer::to_firmware_gait(genes));
}
}  // namespace

TEST_CASE("the twin turns in place at 100/-100 and -100/100 and walks a curve at 100/40 with the trot") {
    const proto::GaitWire g = named("trot");
    const simworld::SteeredWalk straight = simworld::steered_walk(g, 100, 100, kCycles);
    const simworld::SteeredWalk turn = simworld::steered_walk(g, 100, -100, kCycles);
    const simworld::SteeredWalk turn_left = simworld::steered_walk(g, -100, 100, kCycles);
    const simworld::SteeredWalk curve = simworld::steered_walk(g, 100, 40, kCycles);
    for (const auto* w : {&straight, &turn, &turn_left, &curve}) {
        CHECK(w->end_reason == "completed");
        CHECK_FALSE(w->fell);
    }
    MESSAGE("straight: " << straight.deg_per_cycle() << " deg/cycle, " << straight.mm_per_cycle() << " mm/cycle");
    MESSAGE("100/-100: " << turn.deg_per_cycle() << " deg/cycle, " << turn.mm_per_cycle() << " mm/cycle");
    MESSAGE("-100/100: " << turn_left.deg_per_cycle() << " deg/cycle, " << turn_left.mm_per_cycle() << " mm/cycle");
    MESSAGE("100/40: " << curve.deg_per_cycle() << " deg/cycle, " << curve.mm_per_cycle() << " mm/cycle, radius "
                       << curve.radius_mm << " mm");
    // Straight: it walks and hardly turns.
    CHECK(straight.displacement_mm > 60);
    CHECK(std::fabs(straight.heading_change_deg) < 20);
    // 100/-100: the left legs forward, the right ones backward: clockwise from above (a negative
    // heading change), more than 45 deg over the trial, moving little.
    CHECK(turn.heading_change_deg < -45);
    CHECK(turn.displacement_mm < 0.4 * straight.displacement_mm);
    // -100/100: the mirror, counter-clockwise.
    CHECK(turn_left.heading_change_deg > 45);
    CHECK(turn_left.displacement_mm < 0.4 * straight.displacement_mm);
    // 100/40: forward on an arc to the right (clockwise), turning less than in place.
    CHECK(curve.displacement_mm > 0.4 * straight.displacement_mm);
    CHECK(curve.heading_change_deg < straight.heading_change_deg - 10);
    CHECK(curve.heading_change_deg > turn.heading_change_deg);
}
