// The paper's final gaits exist twice: as genes (the named gaits the CLI plays) and in wire units
// (protocol/paper_gaits.h, for tests and benches that drive a firmware directly). They must be
// the same gait once the host converts the genes as it does before SET_GAIT.
#include <doctest/doctest.h>

#include "config/named_gaits.h"
#include "core/wire_convert.h"
#include "protocol/paper_gaits.h"
#include "trainer/genes.h"

namespace {

void check_same(const char* name, const gl::proto::GaitWire& expected) {
    CAPTURE(name);
    const gl::config::NamedGait* n = gl::config::find_named_gait(name);
    REQUIRE(n != nullptr);
    gl::trainer::Genes g;
    g.v = n->genes;
    const gl::proto::GaitWire w = gl::gait_to_wire(gl::trainer::to_firmware_gait(g));
    CHECK(w.period_ms == expected.period_ms);
    for (int i = 0; i < 5; ++i) {
        CAPTURE(i);
        CHECK(w.phase[i] == expected.phase[i]);
        CHECK(w.duty[i] == expected.duty[i]);
    }
    CHECK(w.stride_cmm == expected.stride_cmm);
}

}  // namespace

TEST_CASE("paper-active and paper-passive as genes are the wire gaits of protocol/paper_gaits.h") {
    check_same("paper-active", gl::proto::paper_active_gait_wire());
    check_same("paper-passive", gl::proto::paper_passive_gait_wire());
}
