// gaitlab calibrate-arena: finds the arena's tags in the first frames of a camera/file, reports
// the reprojection error and the camera pose, and saves the calibration (OpenCV YAML).
#include <cstdio>
#include <memory>

#include "command.h"
#include "vision/arena_calibration.h"
#include "vision/frame_source.h"
#include "vision/tag_detector.h"

namespace {

struct Options {
    std::string camera, arena, intrinsics, out = "arena_calibration.yml";
    int frames = 10;
};

gl::cli::CommandRegistrar reg("calibrate-arena", [](CLI::App& app) {
    auto o = std::make_shared<Options>();
    auto* sub =
        app.add_subcommand("calibrate-arena", "locate the arena tags, report reprojection error, save the calibration");
    sub->add_option("--camera", o->camera, "/dev/videoN, an index, a video/image file, an image pattern or sim")
        ->required();
    sub->add_option("--arena", o->arena, "arena TOML file")->required();
    sub->add_option("--intrinsics", o->intrinsics, "camera intrinsics YAML (else estimated from the tags)");
    sub->add_option("--out", o->out, "calibration YAML to write");
    sub->add_option("--frames", o->frames, "frames whose tag corners are averaged")->check(CLI::Range(1, 1000));
    sub->callback([o] {
        gl::vision::ArenaSpec arena = gl::vision::load_arena(o->arena);
        auto src = gl::vision::open_frame_source(o->camera, {}, &arena, nullptr);
        std::optional<gl::vision::Intrinsics> intr;
        if (!o->intrinsics.empty()) intr = gl::vision::load_intrinsics(o->intrinsics);
        else intr = src->known_intrinsics();
        gl::vision::TagDetector det;
        std::map<int, std::pair<std::array<cv::Point2d, 4>, int>> sums;
        cv::Size size;
        gl::vision::Frame f;
        int n = 0;
        while (n < o->frames && src->read(f)) {
            ++n;
            size = f.image.size();
            for (const auto& d : det.detect(f.image)) {
                if (!arena.find_tag(d.id)) continue;
                auto& [s, k] = sums[d.id];
                for (size_t i = 0; i < 4; ++i) s[i] += d.corners[i];
                ++k;
            }
        }
        if (n == 0) throw std::runtime_error("no frame could be read from '" + o->camera + "'");
        std::vector<gl::vision::TagDetection> avg;
        for (auto& [id, sk] : sums) {
            gl::vision::TagDetection d;
            d.id = id;
            for (size_t i = 0; i < 4; ++i) d.corners[i] = sk.first[i] / double(sk.second);
            avg.push_back(d);
        }
        gl::vision::Intrinsics in =
            intr ? intr->scaled_to(size) : gl::vision::estimate_intrinsics_from_tags(avg, arena, size);
        if (!intr)
            std::fprintf(
                stderr,
                "calibrate-arena: no intrinsics: focal length estimated from the tags (f = %.1f px), no distortion\n",
                in.K(0, 0));
        auto cal = gl::vision::calibrate_arena(avg, arena, in);
        gl::vision::save_arena_calibration(o->out, cal);
        cv::Vec3d c = cal.pose.centre();
        std::printf("calibrate-arena: %zu tags (", cal.tag_ids.size());
        for (size_t i = 0; i < cal.tag_ids.size(); ++i) std::printf("%s%d", i ? ", " : "", cal.tag_ids[i]);
        std::printf(") over %d frames; reprojection RMS %.3f px, max %.3f px; camera at (%.1f, %.1f, %.1f) mm -> %s\n",
                    n, cal.reprojection_rms_px, cal.reprojection_max_px, c[0], c[1], c[2], o->out.c_str());
    });
});

}  // namespace
