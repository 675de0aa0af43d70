// Listing V4L2 devices: a directory without video nodes lists nothing, a video* entry that is
// no V4L2 device is listed with the error, and bus-info lookup finds nothing there.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vision/v4l2_devices.h"

using namespace gl::vision;
namespace fs = std::filesystem;

TEST_CASE("V4L2 listing: no devices, and a video node that is not a camera") {
    const fs::path dir = fs::path(GAITLAB_BINARY_DIR) / "test_v4l2_dev";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "null").put('x');
    CHECK(list_v4l2_devices(dir.string()).empty());
    std::ofstream(dir / "video3").put('x');
    std::ofstream(dir / "video1").put('x');
    std::ofstream(dir / "videoX").put('x');  // not a numbered node
    auto devs = list_v4l2_devices(dir.string());
    REQUIRE(devs.size() == 2);
    CHECK(devs[0].path == (dir / "video1").string());
    CHECK(devs[1].path == (dir / "video3").string());
    CHECK(devs[0].error.find("not a V4L2 device") == 0);
    CHECK_FALSE(find_v4l2_by_bus_info("usb-0000:00:14.0-1", dir.string()));
    CHECK(list_v4l2_devices((dir / "missing").string()).empty());
    fs::remove_all(dir);
}
