// The V4L2 video devices on this machine: what `gaitlab cameras` lists, and how a camera that
// came back under another /dev/videoN is found again by its bus info (the USB port it sits on).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace gl::vision {

struct V4l2Control {
    std::string name;
    int minimum = 0, maximum = 0, step = 0, default_value = 0, value = 0;
};

struct V4l2Device {
    std::string path;  // /dev/videoN
    std::string driver, card, bus_info;
    bool capture = false;              // a video capture node (not metadata or output)
    std::vector<std::string> formats;  // "MJPG 640x480 1280x720", one per pixel format
    std::vector<V4l2Control> controls;
    std::string error;  // set when the node could not be opened or queried
};

// One node: its capabilities, formats and controls (error set when it is no V4L2 device).
V4l2Device query_v4l2_device(const std::string& path);
// The video* nodes under `dev_dir`, sorted by number; empty when there are none.
std::vector<V4l2Device> list_v4l2_devices(const std::string& dev_dir = "/dev");
// The capture node under `dev_dir` whose bus info is `bus_info`.
std::optional<std::string> find_v4l2_by_bus_info(const std::string& bus_info, const std::string& dev_dir = "/dev");

}  // namespace gl::vision
