#include "rig/rig.h"

#include <algorithm>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "config/robot_file.h"
#include "config/session_file.h"
#include "core/defaults.h"
#include "link/client.h"
#include "link/port_list.h"
#include "rig/camera_feed.h"
#include "rig/link_probe.h"
#include "rig/link_trial_robot.h"
#include "rig/sim_assistance.h"
#include "vision/arena_spec.h"
#include "vision/camera_model.h"
#include "vision/capture_pose_stream.h"
#include "vision/frame_source.h"
#include "vision/v4l2_devices.h"
#if GAITLAB_HAVE_SIMWORLD
#include "rig/sim_clock.h"
#include "simworld/sim_world.h"
#endif

namespace gl::rig {

std::string default_arena_file() { return std::string(GAITLAB_SOURCE_DIR) + "/config/arena.toml"; }

#if GAITLAB_HAVE_SIMWORLD
namespace {

simworld::FaultTimes fault_times(const config::FaultTimesConfig& c) { return {c.at_s, c.per_hour}; }

// [sim.faults] (config::SimFaultsConfig) as the sim world's fault plan.
void apply_sim_faults(const config::SimFaultsConfig& c, simworld::SimWorldOptions& o) {
    simworld::SimFaultOptions& f = o.faults;
    f.battery.capacity_mah = c.battery_mah;
    f.battery.cells = c.battery_cells;
    f.battery.cell_ohm = c.battery_cell_ohm;
    f.battery.initial_soc = c.battery_soc;
    f.battery.board_ma = c.board_ma;
    f.board_on_pack = c.board_on_pack;
    f.brownout_v = c.brownout_v;
    f.camera_stop = fault_times(c.camera_stop);
    f.camera_stop_s = c.camera_stop_s;
    f.camera_gone = fault_times(c.camera_gone);
    f.camera_gone_s = c.camera_gone_s;
    o.camera.dropout_probability = c.camera_dropout;
    o.camera.delivery = {c.camera_latency_s, c.camera_latency_jitter_s, c.camera_late_probability, c.camera_late_s};
    f.to_board_drop = c.to_board_drop;
    f.to_board_corrupt = c.to_board_corrupt;
    f.to_host_drop = c.to_host_drop;
    f.to_host_corrupt = c.to_host_corrupt;
    f.board_reset = fault_times(c.reset);
    f.reset_cause = c.reset_cause == "external" ? hal::ResetCause::external : hal::ResetCause::watchdog;
    f.replug = fault_times(c.replug);
    f.replug_gap_s = c.replug_gap_s;
    f.jam = fault_times(c.jam);
    f.jam_channel = c.jam_channel;
    f.jam_s = c.jam_s;
    f.push = fault_times(c.push);
    f.push_ns = c.push_ns;
}

}  // namespace
#endif

struct Rig::Impl {
#if GAITLAB_HAVE_SIMWORLD
    std::unique_ptr<simworld::SimWorld> world;
#endif
    std::unique_ptr<link::Client> client;
    std::unique_ptr<LinkTrialRobot> robot;
    std::unique_ptr<CameraFeed> camera;
    std::unique_ptr<vision::PoseStream> owned_poses;
    std::unique_ptr<trainer::Assistance> assistance;
    std::unique_ptr<trainer::PausingAssistance> pausing;
    vision::PoseStream* poses = nullptr;
    std::unique_ptr<LinkProbe> probe;
    std::unique_ptr<trainer::Clock> clock;
    std::string description;
};

Rig::Rig(const RigSpec& spec) : impl_(std::make_unique<Impl>()) {
    robot_cfg_ = spec.robot_file.empty() ? default_robot_config() : config::load_robot_file(spec.robot_file);
    if (!spec.robot_file.empty())
        homing_ = config::load_homing_settings(config::read_text_file(spec.robot_file), spec.robot_file);
    std::string arena_file = spec.arena_file.empty() ? default_arena_file() : spec.arena_file;
    {
        const vision::ArenaSpec a = vision::load_arena(arena_file);
        arena_ = {a.length_mm, a.width_mm};
    }
    bool sim_robot = spec.robot == "sim", sim_camera = spec.camera == "sim";
    if (sim_robot != sim_camera)
        throw std::invalid_argument(
            "--robot sim needs --camera sim and the other way round: the virtual camera films the physics "
            "twin (got --robot " +
            spec.robot + " --camera " + spec.camera + ")");

    link::ClientOptions lo;
    LinkTrialRobotOptions ro;
    if (sim_robot) {
#if GAITLAB_HAVE_SIMWORLD
        simworld::SimWorldOptions wo;
        wo.robot = robot_cfg_;
        wo.arena_file = arena_file;
        wo.eeprom_path = spec.eeprom_file;
        wo.payload_g = spec.payload_g;
        wo.realtime = spec.realtime;
        // Lock-step unless paced to the wall clock: the session is then the same for a seed
        // however loaded the machine is.
        wo.lockstep = !spec.realtime;
        wo.seed = spec.seed;
        wo.auto_recenter = spec.experimenter;
        apply_sim_faults(spec.sim_faults, wo);
        impl_->world = std::make_unique<simworld::SimWorld>(wo);
        impl_->assistance = std::make_unique<SimAssistance>(*impl_->world);
        impl_->pausing = std::make_unique<trainer::PausingAssistance>(*impl_->assistance, true);
        impl_->world->start();
        lo.port = impl_->world->port_path();
        simworld::SimWorld* w = impl_->world.get();
        if (link::LinkDriver* d = w->link_driver()) {
            lo.driver = d;
            lo.first_seq = static_cast<uint8_t>(spec.seed * 37 + 11);  // the board starts with the host
        } else {
            // Realtime over the pty: PING often enough that the world's host-silence guard never
            // has to hold its clock back for long.
            lo.keepalive_period = std::chrono::milliseconds(10);
            ro.keepalive_always = true;
        }
        impl_->poses = &w->poses();
        impl_->clock = std::make_unique<SimClock>(*w);
        ro.clock = impl_->clock.get();
        impl_->description = "robot: sim world (the firmware core in the emulator on " + lo.port +
                             ", driving the MuJoCo twin); camera: virtual camera + vision pipeline";
#else
        throw std::runtime_error("this gaitlab was built without the sim world (host/simworld)");
#endif
    } else {
        lo.port = spec.robot;
        if (spec.robot == "auto") {
            auto found = link::find_board_port();
            if (!found) throw std::runtime_error("--robot auto: no Arduino/CH340/FTDI board found (see gaitlab ports)");
            lo.port = *found;
        }
        vision::ArenaSpec arena = vision::load_arena(arena_file);
        vision::ArenaTrackerConfig tc;
        if (!spec.intrinsics_file.empty()) tc.intrinsics = vision::load_intrinsics(spec.intrinsics_file);
        std::string camera = spec.camera;
        // A webcam that comes back may come back as another /dev/videoN: it is found again by
        // the bus info (its USB port) it had when first opened.
        auto bus_info = std::make_shared<std::string>();
        impl_->camera =
            std::make_unique<CameraFeed>([camera, arena, tc, bus_info]() -> std::unique_ptr<vision::PoseStream> {
                std::unique_ptr<vision::FrameSource> src;
                try {
                    src = vision::open_frame_source(camera, {}, &arena);
                } catch (const std::exception&) {
                    auto moved = vision::find_v4l2_by_bus_info(*bus_info);
                    if (!moved) throw;
                    src = vision::open_frame_source(*moved, {}, &arena);
                }
                if (bus_info->empty() && camera.rfind("/dev/video", 0) == 0)
                    *bus_info = vision::query_v4l2_device(camera).bus_info;
                return std::make_unique<vision::CapturePoseStream>(std::move(src), arena, tc);
            });
        impl_->poses = impl_->camera.get();
        impl_->clock = std::make_unique<trainer::SteadyClock>();
        impl_->description = "robot: board on " + lo.port + "; camera: " + spec.camera;
        impl_->assistance = std::make_unique<trainer::NoAssistance>();
        impl_->pausing = std::make_unique<trainer::PausingAssistance>(*impl_->assistance, false);
    }
    impl_->client = std::make_unique<link::Client>(lo);
    impl_->client->connect();
    impl_->robot = std::make_unique<LinkTrialRobot>(*impl_->client, robot_cfg_, ro);
    impl_->robot->upload_robot();
    LinkProbeOptions po;
    if (CameraFeed* cam = impl_->camera.get()) po.reopen_camera = [cam](std::string& why) { return cam->reopen(why); };
#if GAITLAB_HAVE_SIMWORLD
    if (simworld::SimWorld* w = impl_->world.get()) {
        // The sim world's board lists itself as a USB port would, and its camera reopens.
        po.list_ports = [w] { return w->ports(); };
        po.reopen_camera = [w](std::string& why) {
            if (w->reopen_camera()) return true;
            why = "the sim camera is still gone";
            return false;
        };
    }
#endif
    impl_->probe = std::make_unique<LinkProbe>(*impl_->client, *impl_->robot, po);
}

Rig::~Rig() {
    if (!impl_) return;
    impl_->probe.reset();
    impl_->robot.reset();
    impl_->client.reset();
#if GAITLAB_HAVE_SIMWORLD
    if (impl_->world) impl_->world->stop();
#endif
}

trainer::TrialRobot& Rig::robot() { return *impl_->robot; }
trainer::PausingAssistance& Rig::assistance() { return *impl_->pausing; }
vision::PoseStream& Rig::poses() { return *impl_->poses; }
trainer::RigProbe& Rig::probe() { return *impl_->probe; }

bool Rig::is_sim() const {
#if GAITLAB_HAVE_SIMWORLD
    return impl_->world != nullptr;
#else
    return false;
#endif
}

void Rig::sim_swap_battery() {
#if GAITLAB_HAVE_SIMWORLD
    if (impl_->world) impl_->world->swap_battery();
#endif
}
trainer::Clock& Rig::clock() { return *impl_->clock; }
std::string Rig::describe() const { return impl_->description; }

simworld::SimWorld* Rig::sim_world() {
#if GAITLAB_HAVE_SIMWORLD
    return impl_->world.get();
#else
    return nullptr;
#endif
}

std::string Rig::stats() const {
#if GAITLAB_HAVE_SIMWORLD
    if (impl_->world) {
        auto s = impl_->world->stats();
        std::ostringstream o;
        o.precision(3);
        o << "sim: " << s.sim_time_s << " s virtual in " << s.wall_s << " s wall (x" << s.speedup << "), "
          << s.steps_per_s << " physics steps/s, " << s.frames << " frames (render " << s.render_ms << " ms, track "
          << s.track_ms << " ms per frame)";
        // Where the wall time went: the world's parts, the host's link work inside its waits
        // (lock-step), and the rest (the host: trainer, GA, journal, the link outside its
        // waits; in free-running mode also the loop's waits). Vision inline = render + track +
        // handing the sample over. CPU: every thread (the camera's noise worker included).
        const double world_s = s.board_s + s.physics_s + s.vision_inline_s + s.link_s;
        o << "; wall: firmware " << s.board_s << " s, physics " << s.physics_s << " s, vision inline "
          << s.vision_inline_s << " s (render " << s.render_s << " s, track " << s.track_s << " s), link " << s.link_s
          << " s, rest " << std::max(0.0, s.wall_s - world_s) << " s; cpu " << s.cpu_s << " s";
        if (!s.faults.empty()) {
            o << "; faults:";
            for (const auto& e : s.faults) o << " " << simworld::fault_kind_name(e.kind) << "@" << e.t_s << "s";
        }
        if (s.battery_used_mah > 0 || s.battery_swaps)
            o << "; battery: " << s.battery_used_mah << " mAh used since the last of " << s.battery_swaps << " swaps, "
              << s.battery_v << " V";
        return o.str();
    }
#endif
    return "";
}

}  // namespace gl::rig
