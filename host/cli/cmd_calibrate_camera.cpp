// gaitlab calibrate-camera: camera intrinsics and distortion from chessboard views, written as
// OpenCV's calibration sample writes them (camera_matrix, distortion_coefficients).
#include <cstdio>
#include <memory>

#include "command.h"
#include "vision/camera_calibration.h"
#include "vision/frame_source.h"

namespace {

struct Options {
    std::string camera, out = "intrinsics.yml";
    int cols = 9, rows = 6, views = 15, max_frames = 2000;
    double square_mm = 25;
};

gl::cli::CommandRegistrar reg("calibrate-camera", [](CLI::App& app) {
    auto o = std::make_shared<Options>();
    auto* sub = app.add_subcommand("calibrate-camera", "camera intrinsics from a chessboard; writes an OpenCV YAML");
    sub->add_option("--camera", o->camera,
                    "/dev/videoN, an index, a video file, an image pattern, or sim (synthetic board views)")
        ->required();
    sub->add_option("--out", o->out, "intrinsics YAML to write");
    sub->add_option("--cols", o->cols, "inner corners per chessboard row")->check(CLI::Range(3, 50));
    sub->add_option("--rows", o->rows, "inner corners per chessboard column")->check(CLI::Range(3, 50));
    sub->add_option("--square-mm", o->square_mm, "chessboard square size")->check(CLI::PositiveNumber);
    sub->add_option("--views", o->views, "distinct board views to collect")->check(CLI::Range(3, 200));
    sub->add_option("--max-frames", o->max_frames, "give up after reading this many frames");
    sub->callback([o] {
        gl::vision::ChessboardSpec spec{{o->cols, o->rows}, o->square_mm};
        gl::vision::ChessboardCalibrator cal(spec);
        int read = 0;
        if (o->camera == "sim") {
            // Synthetic views through the virtual camera's lens: a self-check of the procedure.
            auto intr = gl::vision::VirtualCameraConfig::default_intrinsics();
            unsigned seed = 1;
            for (const auto& p : gl::vision::chessboard_demo_poses(spec, o->views)) {
                ++read;
                cal.add_view(gl::vision::render_chessboard(intr, p, spec, 1.0, seed++));
            }
        } else {
            auto src = gl::vision::open_frame_source(o->camera);
            gl::vision::Frame f;
            while (cal.views() < o->views && read < o->max_frames && src->read(f)) {
                ++read;
                if (cal.add_view(f.image))
                    std::fprintf(stderr, "calibrate-camera: view %d/%d\n", cal.views(), o->views);
            }
        }
        auto in = cal.calibrate();
        gl::vision::save_intrinsics(o->out, in, cal.views());
        std::printf(
            "calibrate-camera: %d views from %d frames; RMS reprojection %.3f px; fx %.2f fy %.2f cx %.2f cy %.2f; "
            "k1 %.4f k2 %.4f -> %s\n",
            cal.views(), read, in.rms_px, in.K(0, 0), in.K(1, 1), in.K(0, 2), in.K(1, 2), in.dist.at<double>(0),
            in.dist.at<double>(1), o->out.c_str());
    });
});

}  // namespace
