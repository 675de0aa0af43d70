# gaitlab_vision: capture, LED tracking, AprilTag arena calibration and the virtual camera.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d videoio imgcodecs highgui)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
# Debian's libapriltag 3.3 ships no CMake config: find the library and header directly.
find_library(GAITLAB_APRILTAG_LIB apriltag REQUIRED)
find_path(GAITLAB_APRILTAG_INCLUDE apriltag/apriltag.h REQUIRED)

add_library(gaitlab_vision STATIC
  arena_spec.cpp
  camera_model.cpp
  tag_render.cpp
  plane_renderer.cpp
  virtual_camera.cpp
  tag_detector.cpp
  arena_calibration.cpp
  blob_measure.cpp
  led_tracker.cpp
  arena_tracker.cpp
  frame_source.cpp
  capture_thread.cpp
  capture_pose_stream.cpp
  camera_calibration.cpp
  track_writer.cpp
  v4l2_devices.cpp
)
target_include_directories(gaitlab_vision PUBLIC ${PROJECT_SOURCE_DIR}/host ${GAITLAB_APRILTAG_INCLUDE})
target_link_libraries(gaitlab_vision PUBLIC ${OpenCV_LIBS} tomlplusplus::tomlplusplus Threads::Threads
                                     PRIVATE ${GAITLAB_APRILTAG_LIB})
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_vision CACHE INTERNAL "")
