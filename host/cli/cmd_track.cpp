// gaitlab track: LED floor positions from a camera, video, image sequence or `sim` to a CSV
// (t_s,x_mm,y_mm,valid,reason). The arena is calibrated from the tags visible in the first frames of
// the same input. --view opens a live window with the track overlaid when a display exists.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include "command.h"
#include "vision/capture_pose_stream.h"
#include "vision/track_writer.h"

namespace {

struct TrackOptions {
    std::string camera, arena, intrinsics, out;
    double duration_s = 0;  // 0: until the input ends
    bool view = false;
    double exposure = -1;
    int width = 640, height = 480;
    std::vector<double> start_mm;  // where the LED stands when tracking starts (x y, arena mm)
};

void draw_view(const gl::vision::CapturePoseStream& ps, std::vector<cv::Point2d>& trail,
               const gl::vision::PoseSample& s) {
    cv::Mat img;
    const cv::Mat& f = ps.last_frame().image;
    if (f.channels() == 1) cv::cvtColor(f, img, cv::COLOR_GRAY2BGR);
    else img = f.clone();
    const auto& obs = ps.tracker().last_observation();
    if (obs.valid) trail.push_back(obs.px);
    for (size_t i = 1; i < trail.size(); ++i) cv::line(img, trail[i - 1], trail[i], {0, 200, 0}, 1, cv::LINE_AA);
    if (obs.valid) cv::circle(img, obs.px, 8, {0, 0, 255}, 1, cv::LINE_AA);
    char txt[96];
    std::snprintf(txt, sizeof txt, "%s  x=%.1f y=%.1f mm", gl::vision::to_string(obs.state), s.x_mm, s.y_mm);
    cv::putText(img, txt, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1);
    cv::imshow("gaitlab track", img);
    cv::waitKey(1);
}

gl::cli::CommandRegistrar reg("track", [](CLI::App& app) {
    auto o = std::make_shared<TrackOptions>();
    auto* sub = app.add_subcommand("track", "track the robot's IR LED in arena coordinates, write a CSV");
    sub->add_option("--camera", o->camera,
                    "/dev/videoN, an index, a video file, an image pattern (frames/%04d.png) or sim")
        ->required();
    sub->add_option("--arena", o->arena, "arena TOML file (e.g. config/arena.toml)")->required();
    sub->add_option("--intrinsics", o->intrinsics, "camera intrinsics YAML from calibrate-camera");
    sub->add_option("--out", o->out, "track CSV to write")->required();
    sub->add_option("--duration", o->duration_s, "stop after this many seconds of input (0: until it ends)");
    sub->add_option("--exposure", o->exposure, "manual exposure for a V4L2 camera (driver units)");
    sub->add_option("--width", o->width, "camera width");
    sub->add_option("--height", o->height, "camera height");
    sub->add_flag("--view", o->view, "live view window (only when DISPLAY is set)");
    sub->add_option("--start", o->start_mm,
                    "where the LED stands at the start, X Y in arena mm: the first lock takes the spot there "
                    "(not a brighter static one elsewhere)")
        ->expected(2);
    sub->callback([o] {
        gl::vision::ArenaSpec arena = gl::vision::load_arena(o->arena);
        gl::vision::ArenaTrackerConfig cfg;
        if (!o->intrinsics.empty()) cfg.intrinsics = gl::vision::load_intrinsics(o->intrinsics);
        gl::vision::CameraSettings cs;
        cs.exposure = o->exposure;
        cs.width = o->width;
        cs.height = o->height;
        gl::vision::SimSettings sim;
        if (o->duration_s > 0) sim.duration_s = o->duration_s;
        auto src = gl::vision::open_frame_source(o->camera, cs, &arena, &sim);
        for (const auto& w : src->warnings) std::fprintf(stderr, "gaitlab track: warning: %s\n", w.c_str());
        const bool live = src->is_live();
        gl::vision::CapturePoseStream ps(std::move(src), arena, cfg);
        if (!o->start_mm.empty()) {
            const double x = o->start_mm[0], y = o->start_mm[1];
            if (!(x >= 0 && x <= arena.length_mm && y >= 0 && y <= arena.width_mm)) {
                char why[256];
                std::snprintf(why, sizeof why, "--start %g %g: outside the arena (x 0..%g mm, y 0..%g mm in %s)", x, y,
                              arena.length_mm, arena.width_mm, o->arena.c_str());
                throw std::runtime_error(why);
            }
            ps.expect_led_at(x, y);
        }
        gl::vision::TrackWriter out(o->out);
        const bool view = o->view && std::getenv("DISPLAY") && *std::getenv("DISPLAY");
        if (o->view && !view) std::fprintf(stderr, "gaitlab track: --view ignored: no DISPLAY\n");
        std::vector<cv::Point2d> trail;
        gl::vision::PoseSample s;
        int valid = 0;
        double t_first = -1;
        // A live camera gets a generous first wait (it may take a second to start streaming).
        while (ps.next(s, live ? 3.0 : 30.0)) {
            if (t_first < 0) t_first = s.t_s;
            if (o->duration_s > 0 && s.t_s - t_first > o->duration_s) break;
            out.write(s);
            valid += s.valid;
            if (view) draw_view(ps, trail, s);
        }
        out.close();
        if (!ps.tracker().calibrated())
            throw std::runtime_error("'" + o->camera + "' ended before the arena tags were found; no track written");
        const auto& cal = ps.tracker().calibration();
        auto st = ps.stats();
        std::printf(
            "track: %d rows (%d valid) -> %s; tags used %zu, reprojection RMS %.3f px; frames captured %lld, "
            "dropped %lld (queue) + %lld (source)\n",
            out.rows(), valid, o->out.c_str(), cal.tag_ids.size(), cal.reprojection_rms_px, (long long)st.captured,
            (long long)st.dropped_queue, (long long)st.dropped_source);
    });
});

}  // namespace
