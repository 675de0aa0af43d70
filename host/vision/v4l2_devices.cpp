#include "vision/v4l2_devices.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace gl::vision {

namespace {

namespace fs = std::filesystem;

int xioctl(int fd, unsigned long req, void* arg) {
    int r;
    do r = ioctl(fd, req, arg);
    while (r < 0 && errno == EINTR);
    return r;
}

std::string text(const uint8_t* s, size_t n) {
    return std::string(reinterpret_cast<const char*>(s), strnlen(reinterpret_cast<const char*>(s), n));
}

std::string fourcc(uint32_t f) {
    std::string s;
    for (int i = 0; i < 4; ++i) s += char((f >> (8 * i)) & 0xff);
    return s;
}

void query_formats(int fd, V4l2Device& d) {
    for (uint32_t i = 0;; ++i) {
        v4l2_fmtdesc fd_desc{};
        fd_desc.index = i;
        fd_desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (xioctl(fd, VIDIOC_ENUM_FMT, &fd_desc) < 0) break;
        std::string line = fourcc(fd_desc.pixelformat);
        for (uint32_t k = 0; k < 64; ++k) {
            v4l2_frmsizeenum fs_enum{};
            fs_enum.index = k;
            fs_enum.pixel_format = fd_desc.pixelformat;
            if (xioctl(fd, VIDIOC_ENUM_FRAMESIZES, &fs_enum) < 0) break;
            if (fs_enum.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
                line += " " + std::to_string(fs_enum.discrete.width) + "x" + std::to_string(fs_enum.discrete.height);
            } else {
                line += " " + std::to_string(fs_enum.stepwise.min_width) + "x" +
                        std::to_string(fs_enum.stepwise.min_height) + "-" + std::to_string(fs_enum.stepwise.max_width) +
                        "x" + std::to_string(fs_enum.stepwise.max_height);
                break;
            }
        }
        d.formats.push_back(line);
    }
}

void query_controls(int fd, V4l2Device& d) {
    v4l2_queryctrl q{};
    q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
    while (xioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
        if (!(q.flags & V4L2_CTRL_FLAG_DISABLED) && q.type != V4L2_CTRL_TYPE_CTRL_CLASS) {
            V4l2Control c;
            c.name = text(q.name, sizeof q.name);
            c.minimum = q.minimum;
            c.maximum = q.maximum;
            c.step = q.step;
            c.default_value = q.default_value;
            v4l2_control v{};
            v.id = q.id;
            c.value = xioctl(fd, VIDIOC_G_CTRL, &v) == 0 ? v.value : q.default_value;
            d.controls.push_back(c);
        }
        q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    }
}

}  // namespace

V4l2Device query_v4l2_device(const std::string& path) {
    V4l2Device d;
    d.path = path;
    const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
    if (fd < 0) {
        d.error = std::string("cannot open: ") + std::strerror(errno);
        return d;
    }
    v4l2_capability cap{};
    if (xioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) {
        d.error = std::string("not a V4L2 device (VIDIOC_QUERYCAP: ") + std::strerror(errno) + ")";
        ::close(fd);
        return d;
    }
    d.driver = text(cap.driver, sizeof cap.driver);
    d.card = text(cap.card, sizeof cap.card);
    d.bus_info = text(cap.bus_info, sizeof cap.bus_info);
    const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    d.capture = (caps & V4L2_CAP_VIDEO_CAPTURE) != 0;
    if (d.capture) {
        query_formats(fd, d);
        query_controls(fd, d);
    }
    ::close(fd);
    return d;
}

std::vector<V4l2Device> list_v4l2_devices(const std::string& dev_dir) {
    std::vector<std::pair<int, std::string>> nodes;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dev_dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("video", 0) != 0 || name.size() == 5) continue;
        const std::string num = name.substr(5);
        if (!std::all_of(num.begin(), num.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
        nodes.emplace_back(std::stoi(num), e.path().string());
    }
    std::sort(nodes.begin(), nodes.end());
    std::vector<V4l2Device> out;
    out.reserve(nodes.size());
    for (const auto& n : nodes) out.push_back(query_v4l2_device(n.second));
    return out;
}

std::optional<std::string> find_v4l2_by_bus_info(const std::string& bus_info, const std::string& dev_dir) {
    if (bus_info.empty()) return std::nullopt;
    for (const auto& d : list_v4l2_devices(dev_dir))
        if (d.error.empty() && d.capture && d.bus_info == bus_info) return d.path;
    return std::nullopt;
}

}  // namespace gl::vision
