#include <doctest/doctest.h>
#include <cmath>
#include <random>
#include <stdexcept>
#include "trainer/fitness.h"
#include "trainer/track.h"

using namespace gl::trainer;
using gl::config::FitnessConfig;

namespace {
// Samples at fps along pos(t) for t in [0, duration], with Gaussian jitter sigma.
template <typename Pos>
Track make_track(double duration, double fps, double sigma, unsigned seed, Pos pos) {
    std::mt19937 gen(seed);
    std::normal_distribution<double> n(0.0, sigma);
    Track t;
    const int count = static_cast<int>(std::lround(duration * fps));
    for (int i = 0; i <= count; ++i) {
        double ts = i / fps;
        auto [x, y] = pos(ts);
        t.push_back({10.0 + ts, x + (sigma > 0 ? n(gen) : 0.0), y + (sigma > 0 ? n(gen) : 0.0), true});
    }
    return t;
}
}  // namespace

TEST_CASE("fitness on a hand-computed straight track") {
    // 100 mm along x in 10 s, no noise: d = 100, v = 10, Lpath = 100; W = 50 mJ
    // S = v^2 d / (W Lpath) = 100 * 100 / (50 * 100) = 2.
    Track t = make_track(10, 30, 0, 1, [](double s) { return std::pair{50 + 10 * s, 20.0}; });
    FitnessConfig cfg;
    TrackMetrics m = measure_track(t, cfg);
    REQUIRE(m.valid);
    CHECK(m.d_mm == doctest::Approx(100));
    CHECK(m.duration_s == doctest::Approx(10));
    CHECK(m.v_mm_s == doctest::Approx(10));
    CHECK(m.lpath_mm == doctest::Approx(100));
    CHECK(fitness_score(m, 50, cfg) == doctest::Approx(2.0));
    cfg.kv = 1;
    cfg.kw = 2;  // S = 10 * 100 / (2500 * 100)
    CHECK(fitness_score(m, 50, cfg) == doctest::Approx(0.004));
}

TEST_CASE("an L-shaped path: straightness d/Lpath below 1") {
    // 60 mm along x then 80 mm along y, 14 s at 10 mm/s: d = 100, Lpath = 140.
    Track t = make_track(14, 30, 0, 1, [](double s) {
        double a = 10 * s;
        return a <= 60 ? std::pair{a, 0.0} : std::pair{60.0, a - 60};
    });
    TrackMetrics m = measure_track(t, FitnessConfig{});
    REQUIRE(m.valid);
    CHECK(m.d_mm == doctest::Approx(100).epsilon(0.001));
    // A sharp (non-physical) corner loses at most step*(1 - 1/sqrt 2) = 1.17 mm to the chord.
    CHECK(m.lpath_mm <= 140.0 + 1e-6);
    CHECK(m.lpath_mm >= 140.0 - 4.0 * (1.0 - 1.0 / std::sqrt(2.0)) - 0.5);
    CHECK(m.lpath_mm >= m.d_mm);
}

TEST_CASE("a standing robot with 0.5 mm jitter at 30 fps over 7 s has Lpath of a few mm") {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        Track t = make_track(7, 30, 0.5, seed, [](double) { return std::pair{300.0, 200.0}; });
        TrackMetrics m = measure_track(t, FitnessConfig{});
        REQUIRE(m.valid);
        CHECK(m.raw_lpath_mm > 100);  // what the raw sum would have said
        CHECK(m.lpath_mm < 3.0);
        CHECK(fitness_score(m, 100, FitnessConfig{}) == 0.0);  // d below min_distance_mm
    }
}

TEST_CASE("a noisy straight 200 mm path keeps Lpath within 2 %") {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        Track t = make_track(7, 30, 0.5, seed, [](double s) { return std::pair{100 + 200 * s / 7, 150 + 0.0 * s}; });
        TrackMetrics m = measure_track(t, FitnessConfig{});
        REQUIRE(m.valid);
        CHECK(m.lpath_mm == doctest::Approx(200).epsilon(0.02));
        CHECK(m.d_mm == doctest::Approx(200).epsilon(0.02));
        CHECK(m.raw_lpath_mm > 215);  // the raw sum is inflated
    }
}

TEST_CASE("a noisy circle arc keeps Lpath within 2 % of the true arc (no corner cutting)") {
    for (double radius : {40.0, 80.0, 150.0}) {
        const double arc = radius * M_PI;  // half circle in 7 s
        for (unsigned seed = 1; seed <= 5; ++seed) {
            Track t = make_track(7, 30, 0.5, seed, [&](double s) {
                double a = M_PI * s / 7;
                return std::pair{300 + radius * std::cos(a), 200 + radius * std::sin(a)};
            });
            TrackMetrics m = measure_track(t, FitnessConfig{});
            REQUIRE(m.valid);
            CHECK(m.lpath_mm == doctest::Approx(arc).epsilon(0.02));
            CHECK(m.d_mm == doctest::Approx(2 * radius).epsilon(0.02));
        }
    }
}

TEST_CASE("invalid samples are skipped, too many or too long a gap invalidates the track") {
    FitnessConfig cfg;
    Track t = make_track(10, 30, 0, 1, [](double s) { return std::pair{10 * s, 0.0}; });
    for (std::size_t i = 50; i < 60; ++i) {
        t[i].valid = false;
        t[i].x_mm = 9999;
    }  // 1/3 s lost
    TrackMetrics m = measure_track(t, cfg);
    REQUIRE(m.valid);
    CHECK(m.invalid_samples == 10);
    CHECK(m.lpath_mm == doctest::Approx(100));

    Track gap = t;
    for (std::size_t i = 60; i < 80; ++i) gap[i].valid = false;  // 1 s lost > max_gap_s
    m = measure_track(gap, cfg);
    CHECK_FALSE(m.valid);
    CHECK(m.reason.find("tracking lost") != std::string::npos);

    Track lossy = t;
    for (std::size_t i = 0; i < lossy.size(); i += 3) lossy[i].valid = false;  // 33 % lost, short gaps
    m = measure_track(lossy, cfg);
    CHECK_FALSE(m.valid);
    CHECK(m.reason.find("samples invalid") != std::string::npos);

    Track few(t.begin(), t.begin() + 5);
    CHECK_FALSE(measure_track(few, cfg).valid);
}

TEST_CASE("fitness guards against W <= 0 and invalid tracks") {
    FitnessConfig cfg;
    Track t = make_track(10, 30, 0, 1, [](double s) { return std::pair{10 * s, 0.0}; });
    TrackMetrics m = measure_track(t, cfg);
    CHECK_THROWS_AS(fitness_score(m, 0, cfg), std::invalid_argument);
    CHECK_THROWS_AS(fitness_score(m, -3, cfg), std::invalid_argument);
    CHECK_THROWS_AS(fitness_score(m, NAN, cfg), std::invalid_argument);
    TrackMetrics bad;
    CHECK_THROWS_AS(fitness_score(bad, 10, cfg), std::invalid_argument);
}

TEST_CASE("an invalid track names why its samples were invalid, a camera gap apart from a lost LED") {
    FitnessConfig cfg;
    Track t = make_track(4.0, 20, 0.0, 1, [](double ts) { return std::pair{100 + 50 * ts, 100.0}; });
    for (std::size_t i = 20; i < 50; ++i) {
        t[i].valid = false;
        t[i].reason = i < 26 ? gl::vision::SampleReason::occluded : gl::vision::SampleReason::not_found;
    }
    TrackMetrics m = measure_track(t, cfg);
    CHECK_FALSE(m.valid);
    CHECK(m.reason.find("tracking lost") == 0);
    CHECK(m.reason.find("(not_found 24, occluded 6)") != std::string::npos);
    for (std::size_t i = 20; i < 50; ++i) t[i].reason = gl::vision::SampleReason::camera_gap;
    m = measure_track(t, cfg);
    CHECK(m.reason.find("camera gap") == 0);
    CHECK(m.reason.find("(camera_gap 30)") != std::string::npos);
}

TEST_CASE("track CSV: the reason column, and invalid rows without a position") {
    Track t = parse_track_csv("t_s,x_mm,y_mm,valid,reason\n0,1,2,1,ok\n0.1,,,0,rejected_static\n0.2,,,0,\n", "r.csv");
    REQUIRE(t.size() == 3);
    CHECK(t[0].valid);
    CHECK_FALSE(t[1].valid);
    CHECK(t[1].reason == gl::vision::SampleReason::rejected_static);
    CHECK(t[2].reason == gl::vision::SampleReason::not_found);
    Track back = parse_track_csv(format_track_csv(t), "r2.csv");
    CHECK(back[1].reason == gl::vision::SampleReason::rejected_static);
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm,valid,reason\n0,,,0,lost\n", "r.csv"),
                      doctest::Contains("r.csv:2: column reason: 'lost'"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm,valid\n0,,,1\n", "r.csv"), doctest::Contains("column x_mm"));
}

TEST_CASE("track CSV: header, optional valid column, errors name file and line") {
    Track t = parse_track_csv("t_s,x_mm,y_mm\n0,1,2\n0.5,3,4\r\n\n1,5,6\n", "a.csv");
    REQUIRE(t.size() == 3);
    CHECK(t[1].x_mm == 3);
    CHECK(t[2].t_s == 1);
    CHECK(t[2].valid);
    t = parse_track_csv("valid,t_s,y_mm,x_mm\n1,0,2,1\n0,0.1,0,0\n", "b.csv");
    CHECK(t[0].x_mm == 1);
    CHECK_FALSE(t[1].valid);
    CHECK(parse_track_csv(format_track_csv(t), "c.csv").size() == 2);

    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm\n0,1,2\n0.1,abc,2\n", "f.csv"),
                      doctest::Contains("f.csv:3: column x_mm: 'abc'"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm\n", "f.csv"), doctest::Contains("f.csv:1"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm,speed\n", "f.csv"), doctest::Contains("unknown column 'speed'"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm\n1,0,0\n0.5,0,0\n", "f.csv"),
                      doctest::Contains("f.csv:3: t_s 0.5 goes back in time"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm\n1,0\n", "f.csv"), doctest::Contains("f.csv:2: 2 fields"));
    CHECK_THROWS_WITH(parse_track_csv("t_s,x_mm,y_mm,valid\n1,0,0,2\n", "f.csv"), doctest::Contains("must be 0 or 1"));
    CHECK_THROWS_WITH(read_track_csv("/nonexistent/t.csv"), doctest::Contains("/nonexistent/t.csv"));
}
