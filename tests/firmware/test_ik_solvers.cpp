// The IK keeps no state of its own: solvers with different geometries, interleaved in one
// thread or running in two threads at once, give each geometry's own results.
#include <doctest/doctest.h>

#include <atomic>
#include <bit>
#include <initializer_list>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/five_bar_ik.h"
#include "core/gait_validation.h"
#include "protocol/paper_gaits.h"

using namespace gl;

namespace {

struct FloatResult {
    IkStatus st;
    float front, rear;
    bool operator==(const FloatResult& o) const {
        return st == o.st && std::bit_cast<uint32_t>(front) == std::bit_cast<uint32_t>(o.front) &&
               std::bit_cast<uint32_t>(rear) == std::bit_cast<uint32_t>(o.rear);
    }
};

// The default leg and a longer one with a wider margin: different grids (shift 8 and 7), annuli
// and margins, so a constant of one used for the other changes the answer.
const FiveBarGeometry kLegA{35.0f, 42.0f, 68.0f, 5.0f};
const FiveBarGeometry kLegB{48.0f, 61.0f, 95.0f, 12.0f};

// Targets over both legs' workspaces: most reachable by one, many by both.
std::vector<std::pair<float, float>> targets() {
    std::vector<std::pair<float, float>> t;
    for (float y = -150.0f; y <= -20.0f; y += 6.5f)
        for (float x = -80.0f; x <= 80.0f; x += 7.25f) t.emplace_back(x, y);
    return t;
}

FloatResult solve_free(const FiveBarGeometry& g, float x, float y) {
    FloatResult r{IkStatus::ok, 0.0f, 0.0f};
    r.st = five_bar_ik(g, x, y, r.front, r.rear);
    return r;
}

std::vector<FloatResult> reference(const FiveBarGeometry& g, const std::vector<std::pair<float, float>>& t) {
    std::vector<FloatResult> out;
    out.reserve(t.size());
    for (const auto& p : t) out.push_back(solve_free(g, p.first, p.second));
    return out;
}

}  // namespace

TEST_CASE("five_bar_ik in two threads with different legs gives each thread's single-threaded results") {
    const auto t = targets();
    const std::vector<FloatResult> ref_a = reference(kLegA, t), ref_b = reference(kLegB, t);
    int differ = 0, ok_a = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        differ += !(ref_a[i] == ref_b[i]);
        ok_a += ref_a[i].st == IkStatus::ok;
    }
    REQUIRE(differ > static_cast<int>(t.size()) / 2);  // the two legs really answer differently
    REQUIRE(ok_a > 100);
    std::atomic<int> go{0};
    std::atomic<long> wrong_a{0}, wrong_b{0};
    auto run = [&](const FiveBarGeometry& g, const std::vector<FloatResult>& ref, std::atomic<long>& wrong) {
        ++go;
        while (go.load() < 2) {
        }
        long w = 0;
        for (int iter = 0; iter < 3000; ++iter)
            for (size_t i = 0; i < t.size(); ++i) w += !(solve_free(g, t[i].first, t[i].second) == ref[i]);
        wrong = w;
    };
    std::thread a(run, std::cref(kLegA), std::cref(ref_a), std::ref(wrong_a));
    std::thread b(run, std::cref(kLegB), std::cref(ref_b), std::ref(wrong_b));
    a.join();
    b.join();
    CHECK(wrong_a.load() == 0);
    CHECK(wrong_b.load() == 0);
}

TEST_CASE("validate_gait in two threads with different geometries gives each thread's single-threaded verdicts") {
    // The firmware's validation runs the integer IK over the whole foot path: the default leg
    // standing so low that the longest strides leave its reach, and one a third larger in every
    // length (another grid, annulus and margin) that reaches them all.
    proto::GeometryWire geo_a{1, 3500, 4200, 6800, 500, 9800, 1500, 0, 2000, 600};
    proto::GeometryWire geo_b{2, 4800, 6100, 9500, 1200, 11000, 2500, 300, 2000, 600};
    REQUIRE(check_geometry(geo_a).ok);
    REQUIRE(check_geometry(geo_b).ok);
    // The paper's gaits, and strides from short to beyond one leg's reach.
    std::vector<proto::GaitWire> gaits;
    for (uint16_t stride : {1500, 3500, 5000, 5800, 6000}) {
        proto::GaitWire a = proto::paper_active_gait_wire(), p = proto::paper_passive_gait_wire();
        a.stride_cmm = p.stride_cmm = stride;
        gaits.push_back(a);
        gaits.push_back(p);
    }
    auto verdicts = [&](const proto::GeometryWire& geo) {
        std::vector<ParamCheck> v;
        v.reserve(gaits.size());
        for (const auto& g : gaits) v.push_back(validate_gait(g, geo));
        return v;
    };
    auto same = [](const ParamCheck& x, const ParamCheck& y) {
        return x.ok == y.ok && x.param_index == y.param_index && x.ik == y.ik;
    };
    const std::vector<ParamCheck> ref_a = verdicts(geo_a), ref_b = verdicts(geo_b);
    int differ = 0;
    for (size_t i = 0; i < gaits.size(); ++i) differ += !same(ref_a[i], ref_b[i]);
    REQUIRE(differ > 0);  // some stride is reachable on one robot only
    std::atomic<int> go{0};
    std::atomic<long> wrong_a{0}, wrong_b{0};
    auto run = [&](const proto::GeometryWire& geo, const std::vector<ParamCheck>& ref, std::atomic<long>& wrong) {
        ++go;
        while (go.load() < 2) {
        }
        long w = 0;
        for (int iter = 0; iter < 1500; ++iter)
            for (size_t i = 0; i < gaits.size(); ++i) w += !same(validate_gait(gaits[i], geo), ref[i]);
        wrong = w;
    };
    std::thread a(run, std::cref(geo_a), std::cref(ref_a), std::ref(wrong_a));
    std::thread b(run, std::cref(geo_b), std::cref(ref_b), std::ref(wrong_b));
    a.join();
    b.join();
    CHECK(wrong_a.load() == 0);
    CHECK(wrong_b.load() == 0);
}

namespace {

struct QResult {
    IkStatus st;
    int32_t front, rear;
    bool reach_agrees;  // reach() gave st too
    bool operator==(const QResult& o) const {
        return st == o.st && front == o.front && rear == o.rear && reach_agrees == o.reach_agrees;
    }
};

// The integer form of the two legs (wire units).
const FiveBarGeometryQ kLegQA{3500, 4200, 6800, 500};
const FiveBarGeometryQ kLegQB{4800, 6100, 9500, 1200};

QResult solve_q(FiveBarSolverQ& s, const FiveBarGeometryQ& g, int32_t x_q8, int32_t y_q8) {
    QResult r{IkStatus::ok, 0, 0, false};
    r.st = s.ik(g, x_q8, y_q8, r.front, r.rear);
    r.reach_agrees = s.reach(g, x_q8, y_q8) == r.st;
    return r;
}

std::vector<std::pair<int32_t, int32_t>> targets_q() {
    std::vector<std::pair<int32_t, int32_t>> t;
    for (const auto& p : targets())
        t.emplace_back(static_cast<int32_t>(p.first * 256.0f), static_cast<int32_t>(p.second * 256.0f));
    return t;
}

// Each target solved by a solver that has only ever seen this geometry.
std::vector<QResult> reference_q(const FiveBarGeometryQ& g, const std::vector<std::pair<int32_t, int32_t>>& t) {
    FiveBarSolverQ s;
    std::vector<QResult> out;
    out.reserve(t.size());
    for (const auto& p : t) out.push_back(solve_q(s, g, p.first, p.second));
    return out;
}

}  // namespace

TEST_CASE("integer solvers of two legs interleaved, and one solver switching legs, give each leg's own results") {
    const auto t = targets_q();
    const std::vector<QResult> ref_a = reference_q(kLegQA, t), ref_b = reference_q(kLegQB, t);
    int differ = 0;
    for (size_t i = 0; i < t.size(); ++i) differ += !(ref_a[i] == ref_b[i]);
    REQUIRE(differ > static_cast<int>(t.size()) / 2);
    FiveBarSolverQ sa, sb, both;
    int wrong = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        wrong += !(solve_q(sa, kLegQA, t[i].first, t[i].second) == ref_a[i]);
        wrong += !(solve_q(sb, kLegQB, t[i].first, t[i].second) == ref_b[i]);
        // One solver, the geometry changing at every call: rebuilt each time, the same answers.
        wrong += !(solve_q(both, kLegQA, t[i].first, t[i].second) == ref_a[i]);
        wrong += !(solve_q(both, kLegQB, t[i].first, t[i].second) == ref_b[i]);
    }
    CHECK(wrong == 0);
    // The float solvers likewise.
    const auto tf = targets();
    const std::vector<FloatResult> fa = reference(kLegA, tf), fb = reference(kLegB, tf);
    FiveBarSolver ka, kb;
    int wrong_f = 0;
    for (size_t i = 0; i < tf.size(); ++i) {
        FloatResult ra{IkStatus::ok, 0.0f, 0.0f}, rb{IkStatus::ok, 0.0f, 0.0f};
        ra.st = ka.ik(kLegA, tf[i].first, tf[i].second, ra.front, ra.rear);
        rb.st = kb.ik(kLegB, tf[i].first, tf[i].second, rb.front, rb.rear);
        wrong_f += !(ra == fa[i]) + !(rb == fb[i]);
    }
    CHECK(wrong_f == 0);
}

TEST_CASE("integer solvers in two threads with different legs give each thread's single-threaded results") {
    const auto t = targets_q();
    const std::vector<QResult> ref_a = reference_q(kLegQA, t), ref_b = reference_q(kLegQB, t);
    std::atomic<int> go{0};
    std::atomic<long> wrong_a{0}, wrong_b{0};
    auto run = [&](const FiveBarGeometryQ& g, const std::vector<QResult>& ref, std::atomic<long>& wrong) {
        FiveBarSolverQ s;  // each thread its own, as each board its own
        ++go;
        while (go.load() < 2) {
        }
        long w = 0;
        for (int iter = 0; iter < 3000; ++iter)
            for (size_t i = 0; i < t.size(); ++i) w += !(solve_q(s, g, t[i].first, t[i].second) == ref[i]);
        wrong = w;
    };
    std::thread a(run, std::cref(kLegQA), std::cref(ref_a), std::ref(wrong_a));
    std::thread b(run, std::cref(kLegQB), std::cref(ref_b), std::ref(wrong_b));
    a.join();
    b.join();
    CHECK(wrong_a.load() == 0);
    CHECK(wrong_b.load() == 0);
}
