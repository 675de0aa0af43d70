#include "simworld/fault_injector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "emulated_board.h"
#include "pseudo_terminal.h"

namespace gl::simworld {

const char* fault_kind_name(FaultKind kind) {
    switch (kind) {
    case FaultKind::battery_swap: return "battery_swap";
    case FaultKind::brownout: return "brownout";
    case FaultKind::board_reset: return "board_reset";
    case FaultKind::unplug: return "unplug";
    case FaultKind::replug: return "replug";
    case FaultKind::camera_stop: return "camera_stop";
    case FaultKind::camera_gone: return "camera_gone";
    case FaultKind::camera_reopen: return "camera_reopen";
    case FaultKind::jam: return "jam";
    case FaultKind::unjam: return "unjam";
    case FaultKind::push: return "push";
    }
    return "unknown";
}

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();
constexpr double kBrownoutHysteresisV = 0.1;
constexpr double kPushDurationS = 0.05;

uint64_t stream_seed(uint64_t seed, uint64_t stream) {
    std::seed_seq s{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(stream)};
    uint32_t out[2];
    s.generate(out, out + 2);
    return (static_cast<uint64_t>(out[0]) << 32) | out[1];
}

double exponential(std::mt19937_64& rng, double rate_per_s) {
    return std::exponential_distribution<double>(rate_per_s)(rng);
}

}  // namespace

FaultTimer::FaultTimer(const FaultTimes& times, uint64_t seed) : at_(times.at_s), rng_(seed) {
    for (double t : at_)
        if (!(std::isfinite(t) && t >= 0)) throw std::invalid_argument("sim faults: a time must be a number >= 0");
    if (!(std::isfinite(times.per_hour) && times.per_hour >= 0))
        throw std::invalid_argument("sim faults: a rate per hour must be a number >= 0");
    std::sort(at_.begin(), at_.end());
    rate_per_s_ = times.per_hour / 3600.0;
    next_random_ = rate_per_s_ > 0 ? exponential(rng_, rate_per_s_) : kNever;
}

bool FaultTimer::due(double t_s) {
    if (next_at_ < at_.size() && at_[next_at_] <= t_s) {
        ++next_at_;
        return true;
    }
    if (next_random_ <= t_s) {
        next_random_ += exponential(rng_, rate_per_s_);
        return true;
    }
    return false;
}

std::string sim_usb_serial(uint64_t seed) {
    std::mt19937_64 rng(stream_seed(seed, 100));
    std::string s;
    char hex[4];
    for (int i = 0; i < 10; ++i) {
        std::snprintf(hex, sizeof hex, "%02X", static_cast<unsigned>(rng() & 0xFF));
        s += hex;
    }
    return s;
}

FaultInjector::FaultInjector(const SimWorldOptions& options, emu::EmulatedBoard& board, twin::Twin& twin,
                             CountingTransport& transport, PoseQueue& poses)
    : opt_(options),
      f_(options.faults),
      board_(board),
      twin_(twin),
      transport_(transport),
      poses_(poses),
      camera_stop_(f_.camera_stop, stream_seed(options.seed, 1)),
      camera_gone_(f_.camera_gone, stream_seed(options.seed, 2)),
      board_reset_(f_.board_reset, stream_seed(options.seed, 3)),
      replug_(f_.replug, stream_seed(options.seed, 4)),
      jam_(f_.jam, stream_seed(options.seed, 5)),
      push_(f_.push, stream_seed(options.seed, 6)),
      serial_(options.usb_serial.empty() ? sim_usb_serial(options.seed) : options.usb_serial) {
    auto positive = [](double v) { return std::isfinite(v) && v >= 0; };
    if (!positive(f_.camera_stop_s) || !positive(f_.camera_gone_s) || !positive(f_.replug_gap_s) ||
        !positive(f_.jam_s) || !positive(f_.push_ns) || !positive(f_.brownout_v))
        throw std::invalid_argument(
            "SimFaultOptions: camera_stop_s, camera_gone_s, replug_gap_s, jam_s, push_ns and brownout_v must be >= 0");
    if (f_.jam_channel < 0 || f_.jam_channel >= static_cast<int>(hal::kServoCount))
        throw std::invalid_argument("SimFaultOptions.jam_channel = " + std::to_string(f_.jam_channel) +
                                    ": must be a servo channel in [0, 8]");
    if (f_.reset_cause != hal::ResetCause::watchdog && f_.reset_cause != hal::ResetCause::external)
        throw std::invalid_argument("SimFaultOptions.reset_cause must be watchdog or external");
    port_ = transport_.port().path;
}

FaultInjector::~FaultInjector() = default;

void FaultInjector::record(LoopStats& stats, FaultKind kind, double t_s, double value) {
    stats.faults.push_back({kind, t_s, value});
}

void FaultInjector::publish_port(const std::string& path) {
    std::lock_guard l(m_);
    port_ = path;
}

std::string FaultInjector::port_path() const {
    std::lock_guard l(m_);
    return port_;
}

std::vector<link::PortInfo> FaultInjector::ports() const {
    std::lock_guard l(m_);
    if (port_.empty()) return {};
    link::PortInfo p;
    p.path = port_;
    p.description = "gaitlab sim board (emulated " + link::known_board(opt_.usb_vid, opt_.usb_pid) + ")";
    p.transport = "usb";
    p.usb_vid = opt_.usb_vid;
    p.usb_pid = opt_.usb_pid;
    p.manufacturer = "gaitlab sim";
    p.product = "emulated board";
    p.serial = serial_;
    p.board = link::known_board(opt_.usb_vid, opt_.usb_pid);
    return {p};
}

void FaultInjector::unplug(double t_s, LoopStats& stats) {
    // The next port is made while the old one still exists, so it gets another path.
    spare_ = opt_.lockstep ? WirePort::make_wire(++plugs_) : WirePort::make_pty("");
    transport_.unplug();
    publish_port("");
    plug_at_ = t_s + f_.replug_gap_s;
    if (!f_.board_on_pack) board_.power_off();
    ++stats.unplugs;
    record(stats, FaultKind::unplug, t_s, 0);
}

void FaultInjector::plug(double t_s, LoopStats& stats) {
    if (spare_.pty && !opt_.pty_symlink.empty()) spare_.pty->set_symlink(opt_.pty_symlink);
    const std::string path = spare_.path;
    transport_.plug(std::move(spare_));
    spare_ = WirePort{};
    plug_at_ = -1;
    publish_port(path);
    if (!f_.board_on_pack) board_.reset(hal::ResetCause::power_on);
    ++stats.replugs;
    record(stats, FaultKind::replug, t_s, 0);
}

void FaultInjector::check_supply(double t_s, LoopStats& stats) {
    if (!f_.board_on_pack || f_.battery.capacity_mah == 0) return;
    const double v = twin_.battery_voltage_v();
    if (!browned_ && v < f_.brownout_v) {
        browned_ = true;
        board_.power_off();
        ++stats.brownouts;
        record(stats, FaultKind::brownout, t_s, v);
    } else if (browned_ && v >= f_.brownout_v + kBrownoutHysteresisV) {
        browned_ = false;
        board_.reset(hal::ResetCause::brown_out);
    }
}

void FaultInjector::apply_requests(double t_s, LoopStats& stats) {
    for (int n = swap_requests_.exchange(0); n > 0; --n) {
        const double soc = twin_.battery_soc();
        twin_.swap_battery();
        ++stats.battery_swaps;
        record(stats, FaultKind::battery_swap, t_s, soc);
        if (f_.board_on_pack) {  // the pack out and a new one in: the board's supply went and came back
            browned_ = false;
            if (board_.booted() || !board_.powered()) board_.reset(hal::ResetCause::power_on);
        }
    }
}

void FaultInjector::after_step(double t_s, LoopStats& stats) {
    apply_requests(t_s, stats);
    check_supply(t_s, stats);
    if (plug_at_ >= 0 && t_s >= plug_at_) plug(t_s, stats);
    while (replug_.due(t_s))
        if (plug_at_ < 0) unplug(t_s, stats);
    while (board_reset_.due(t_s)) {
        if (!board_.powered()) continue;
        board_.reset(f_.reset_cause);
        ++stats.board_resets;
        record(stats, FaultKind::board_reset, t_s, static_cast<double>(f_.reset_cause));
    }
    while (camera_stop_.due(t_s)) {
        blind_until_ = std::max(blind_until_, t_s + f_.camera_stop_s);
        ++stats.camera_stops;
        record(stats, FaultKind::camera_stop, t_s, f_.camera_stop_s);
    }
    while (camera_gone_.due(t_s)) {
        if (poses_.failed()) continue;
        poses_.fail(t_s + f_.camera_gone_s);
        ++stats.camera_gone;
        record(stats, FaultKind::camera_gone, t_s, t_s + f_.camera_gone_s);
    }
    if (unjam_at_ >= 0 && t_s >= unjam_at_) {
        twin_.jam_servo(f_.jam_channel, false);
        unjam_at_ = -1;
        record(stats, FaultKind::unjam, t_s, f_.jam_channel);
    }
    while (jam_.due(t_s)) {
        if (twin_.servo_jammed(f_.jam_channel)) continue;
        twin_.jam_servo(f_.jam_channel, true);
        if (f_.jam_s > 0) unjam_at_ = t_s + f_.jam_s;
        ++stats.jams;
        record(stats, FaultKind::jam, t_s, f_.jam_channel);
    }
    while (push_.due(t_s)) {
        if (twin_.options().fixed_base) continue;
        const double left = twin_.led_pose().heading_rad + M_PI / 2;
        twin_.push(f_.push_ns, left, kPushDurationS);
        ++stats.pushes;
        record(stats, FaultKind::push, t_s, f_.push_ns);
    }
}

bool FaultInjector::camera_blind(double t_s) const { return t_s < blind_until_ || poses_.failed(); }

}  // namespace gl::simworld
