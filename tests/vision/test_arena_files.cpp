// Arena TOML, intrinsics and arena-calibration files: parsing, errors naming file/line/key,
// round trips; clear errors for missing cameras and unreadable files.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "vision/arena_calibration.h"
#include "vision/arena_spec.h"
#include "vision/camera_model.h"
#include "vision/frame_source.h"

using namespace gl::vision;

static std::string tmp(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("gaitlab_vision_" + name)).string();
}

static std::string error_of(auto&& fn) {
    try {
        fn();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("the default arena file parses to 600 x 400 mm with four 40 mm tags") {
    ArenaSpec a = load_arena(std::string(GAITLAB_SOURCE_DIR) + "/config/arena.toml");
    CHECK(a.length_mm == 600);
    CHECK(a.width_mm == 400);
    CHECK(a.led_height_mm == 50);
    REQUIRE(a.tags.size() == 4);
    CHECK(a.find_tag(2)->x_mm == 630);
    CHECK(a.find_tag(2)->size_mm == 40);
    auto c = a.find_tag(0)->corners();
    // libapriltag corner order: bottom-left, bottom-right, top-right, top-left (top = +y).
    CHECK(c[0][0] == -50);
    CHECK(c[0][1] == -50);
    CHECK(c[2][0] == -10);
    CHECK(c[2][1] == -10);
}

TEST_CASE("arena TOML round-trips through arena_to_toml") {
    ArenaSpec a = ArenaSpec::default_arena();
    a.led_height_mm = 47.5;
    a.tags[1].x_mm = 612.25;
    ArenaSpec b = parse_arena(arena_to_toml(a), "roundtrip");
    CHECK(b.led_height_mm == 47.5);
    REQUIRE(b.tags.size() == a.tags.size());
    CHECK(b.tags[1].x_mm == 612.25);
}

TEST_CASE("arena TOML errors name the file, the line and the key") {
    const std::string base = "width_mm = 400\nlength_mm = 600\nled_height_mm = 50\n";
    std::string e =
        error_of([&] { parse_arena(base + "[[tags]]\nid = 1\nx_mm = 0\ny_mm = 0\nsize_mm = -4\n", "a.toml"); });
    CHECK(e.find("a.toml:8") != std::string::npos);
    CHECK(e.find("tags[0].size_mm") != std::string::npos);
    e = error_of([&] {
        parse_arena("width_mm = 400\nled_height_mm = 50\n[[tags]]\nid=0\nx_mm=0\ny_mm=0\nsize_mm=1\n", "b.toml");
    });
    CHECK(e.find("length_mm") != std::string::npos);
    e = error_of([&] {
        parse_arena(
            base +
                "[[tags]]\nid = 1\nx_mm = 0\ny_mm = 0\nsize_mm = 4\n[[tags]]\nid = 1\nx_mm = 9\ny_mm = 0\nsize_mm = 4\n",
            "c.toml");
    });
    CHECK(e.find("duplicate tag id 1") != std::string::npos);
    CHECK(e.find("c.toml:10") != std::string::npos);
    e = error_of([&] { parse_arena(base + "[[tags]]\nid = 1\nx_mm = \"left\"\ny_mm = 0\nsize_mm = 4\n", "d.toml"); });
    CHECK(e.find("d.toml:6") != std::string::npos);
    CHECK(e.find("tags[0].x_mm") != std::string::npos);
    e = error_of([&] { parse_arena("width_mm = = 3\n", "e.toml"); });
    CHECK(e.find("e.toml:1") != std::string::npos);
    e = error_of([&] { load_arena("/nonexistent/arena.toml"); });
    CHECK(e.find("/nonexistent/arena.toml") != std::string::npos);
}

TEST_CASE("intrinsics YAML round-trips with OpenCV's keys") {
    Intrinsics in = VirtualCameraConfig::default_intrinsics();
    in.rms_px = 0.123;
    std::string p = tmp("intr.yml");
    save_intrinsics(p, in, 12);
    std::ifstream f(p);
    std::string text((std::istreambuf_iterator<char>(f)), {});
    CHECK(text.find("camera_matrix") != std::string::npos);
    CHECK(text.find("distortion_coefficients") != std::string::npos);
    Intrinsics b = load_intrinsics(p);
    CHECK(b.K(0, 0) == doctest::Approx(800));
    CHECK(b.K(1, 2) == doctest::Approx(237));
    CHECK(b.dist.at<double>(0) == doctest::Approx(-0.12));
    CHECK(b.image_size == cv::Size(640, 480));
    CHECK(b.rms_px == doctest::Approx(0.123));
    std::remove(p.c_str());
}

TEST_CASE("a bad intrinsics file gives an error naming the file or the key") {
    CHECK(error_of([] { load_intrinsics("/nonexistent/cam.yml"); }).find("/nonexistent/cam.yml") != std::string::npos);
    std::string p = tmp("bad.yml");
    {
        cv::FileStorage fs(p, cv::FileStorage::WRITE);
        fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
    }
    CHECK(error_of([&] { load_intrinsics(p); }).find("camera_matrix") != std::string::npos);
    std::remove(p.c_str());
}

TEST_CASE("arena calibration file round-trips: same floor projection") {
    ArenaCalibration cal;
    cal.intrinsics = VirtualCameraConfig::default_intrinsics();
    cal.pose = VirtualCameraConfig{}.pose();
    cal.tag_ids = {0, 1, 3};
    cal.reprojection_rms_px = 0.08;
    std::string p = tmp("cal.yml");
    save_arena_calibration(p, cal);
    ArenaCalibration b = load_arena_calibration(p);
    cv::Point2d q1 = cal.floor_projection({100.3, 400.7}, 50), q2 = b.floor_projection({100.3, 400.7}, 50);
    CHECK(q2.x == doctest::Approx(q1.x).epsilon(1e-9));
    CHECK(q2.y == doctest::Approx(q1.y).epsilon(1e-9));
    CHECK(b.tag_ids == std::vector<int>{0, 1, 3});
    std::remove(p.c_str());
}

TEST_CASE("missing cameras and unreadable files give errors naming them") {
    std::string e = error_of([] { open_frame_source("/dev/video97"); });
    CHECK(e.find("/dev/video97") != std::string::npos);
    e = error_of([] { open_frame_source("/nonexistent/run.mp4"); });
    CHECK(e.find("/nonexistent/run.mp4") != std::string::npos);
    e = error_of([] { open_frame_source("/nonexistent/frames/%04d.png"); });
    CHECK(e.find("/nonexistent/frames/%04d.png") != std::string::npos);
    std::string junk = tmp("junk.png");
    std::ofstream(junk) << "not an image";
    e = error_of([&] { open_frame_source(junk); });
    CHECK(e.find(junk) != std::string::npos);
    std::remove(junk.c_str());
}

TEST_CASE("an image sequence pattern reads %0Nd frames in order and refuses any other conversion") {
    const std::filesystem::path dir = tmp("sequence");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    for (int i = 1; i <= 3; ++i) {
        cv::Mat img(8, 8, CV_8UC1, cv::Scalar(40 * i));
        REQUIRE(cv::imwrite((dir / ("f100%_" + std::string(i < 10 ? "00" : "0") + std::to_string(i) + ".png")).string(),
                            img));
    }
    auto src = open_frame_source((dir / "f100%%_%03d.png").string());
    Frame f;
    for (int i = 1; i <= 3; ++i) {
        REQUIRE(src->read(f));
        CHECK(f.index == i - 1);
        CHECK(f.image.at<uint8_t>(0, 0) == 40 * i);
    }
    CHECK_FALSE(src->read(f));

    // A conversion other than one %d / %0Nd would make printf read an argument that is not there.
    for (const char* bad : {"%s.png", "%03d_%03d.png", "%5d.png", "%0d.png", "%n%d.png", "f%.png"}) {
        const std::string pattern = (dir / bad).string();
        std::string e = error_of([&] { open_frame_source(pattern); });
        CHECK_MESSAGE(e.find("image sequence '" + pattern + "'") != std::string::npos, bad, ": ", e);
    }
    std::filesystem::remove_all(dir);
}
