#include <doctest/doctest.h>

#include <toml++/toml.h>

#include "session/session_overrides.h"

using gl::session::apply_session_overrides;

TEST_CASE("overrides change only the overridden values and keep the file's comments") {
    const std::string text = "name = \"x\"\n[ga]\ngenerations = 15   # paper\nseed = 1\nrho = 0.2\n[trial]\nseed = 4\n";
    std::string out = apply_session_overrides(text, "s.toml", 42ULL, 3);
    auto t = toml::parse(out);
    CHECK(t["ga"]["seed"].value<int64_t>() == 42);
    CHECK(t["ga"]["generations"].value<int64_t>() == 3);
    CHECK(t["ga"]["rho"].value<double>() == 0.2);
    CHECK(t["trial"]["seed"].value<int64_t>() == 4);  // a key of the same name elsewhere is untouched
    CHECK(out.find("# paper") != std::string::npos);
    CHECK(apply_session_overrides(text, "s.toml", std::nullopt, std::nullopt) == text);
}

TEST_CASE("overrides are inserted when the key or the [ga] table is missing") {
    auto t1 = toml::parse(apply_session_overrides("[ga]\nrho = 0.3\n", "s.toml", 7ULL, std::nullopt));
    CHECK(t1["ga"]["seed"].value<int64_t>() == 7);
    CHECK(t1["ga"]["rho"].value<double>() == 0.3);
    auto t2 = toml::parse(apply_session_overrides("name = \"y\"\n", "s.toml", std::nullopt, 2));
    CHECK(t2["ga"]["generations"].value<int64_t>() == 2);
}

TEST_CASE("an override that cannot be applied is an error naming the file") {
    CHECK_THROWS_WITH(apply_session_overrides("ga = { seed = 1 }\n", "inline.toml", 5ULL, std::nullopt),
                      doctest::Contains("inline.toml"));
    CHECK_THROWS_WITH(apply_session_overrides("[ga\n", "broken.toml", 5ULL, std::nullopt),
                      doctest::Contains("broken.toml"));
}
