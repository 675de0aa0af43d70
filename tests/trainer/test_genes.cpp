#include <doctest/doctest.h>
#include <stdexcept>
#include "trainer/genes.h"
#include "trainer/plain_number.h"
#include "trainer/rng.h"

using namespace gl::trainer;

TEST_CASE("paper gaits by name carry the spec §3 values") {
    Genes a = parse_gene_string("paper-active");
    CHECK(a.T_ms() == 790);
    CHECK(a.phase(0) == 0.58);
    CHECK(a.duty(0) == 0.56);
    CHECK(a.phase(3) == 0.20);
    CHECK(a.duty(3) == 0.52);
    CHECK(a.phase(4) == 0.08);
    CHECK(a.duty(4) == 0.50);
    CHECK(a.L_mm() == 35);
    Genes p = named_gait("paper-passive");
    CHECK(p.T_ms() == 950);
    CHECK(p.duty(2) == 0.0);  // psi3 = 0, valid though outside the search bounds
    CHECK(p.duty(3) == 0.96);
    CHECK(p.duty(4) == 0.0);
    for (const char* n : {"walk", "rack", "amble", "canter", "trot", "gallop", "paper-active", "paper-passive"})
        CHECK_NOTHROW(check_validity(named_gait(n)));
}

TEST_CASE("gene strings: 12 numbers in spec §3 order") {
    Genes g = parse_gene_string(" 790, 0.58,0.56,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,35 ");
    CHECK(g == named_gait("paper-active"));
    CHECK(parse_gene_string(format_genes(g)) == g);
    CHECK(format_genes(g) == "790,0.58,0.56,0.13,0.3,0.13,0.43,0.2,0.52,0.08,0.5,35");
    gl::Gait fw = to_firmware_gait(g);
    CHECK(fw.period_ms == 790.0f);
    CHECK(fw.phase[4] == 0.08f);
    CHECK(fw.duty[1] == 0.30f);
    CHECK(fw.stride_mm == 35.0f);
}

TEST_CASE("gene string errors name the gene") {
    CHECK_THROWS_WITH(parse_gene_string("790,0.58,0.56"), doctest::Contains("3 genes, expected 12"));
    CHECK_THROWS_WITH(parse_gene_string("790,0.58,x,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,35"),
                      doctest::Contains("gene 3 (psi1)"));
    CHECK_THROWS_WITH(parse_gene_string("90,0.58,0.56,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,35"),
                      doctest::Contains("T_ms"));
    CHECK_THROWS_WITH(parse_gene_string("790,1.0,0.56,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,35"),
                      doctest::Contains("phi1"));
    CHECK_THROWS_WITH(parse_gene_string("790,0.58,0.56,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,61"),
                      doctest::Contains("L_mm"));
    CHECK_THROWS_WITH(parse_gene_string("790,0.58,0.56,0.13,0.30,0.13,0.43,0.20,0.52,0.08,0.50,35,1"),
                      doctest::Contains("more than 12"));
    CHECK_THROWS_WITH(parse_gene_string("moonwalk"), doctest::Contains("unknown gait name 'moonwalk'"));
}

TEST_CASE("plain numbers never use exponents") {
    CHECK(plain_number(790) == "790");
    CHECK(plain_number(0.58) == "0.58");
    CHECK(plain_number(0.000123456789) == "0.000123457");
    CHECK(plain_number(-2.5) == "-2.5");
    CHECK(plain_number(1234567.8) == "1234568");
    CHECK(plain_number(0) == "0");
}

TEST_CASE("RNG state round-trips through text") {
    Rng a(7);
    for (int i = 0; i < 100; ++i) a.uniform01();
    Rng b = Rng::from_state(a.state());
    for (int i = 0; i < 50; ++i) CHECK(a.uniform01() == b.uniform01());
    CHECK(a.index(1000) == b.index(1000));
    CHECK_THROWS_AS(Rng::from_state("not a state"), std::invalid_argument);
    Rng c(7), d(8);
    CHECK(c.uniform01() != d.uniform01());
}
