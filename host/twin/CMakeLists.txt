# The physics twin: a MuJoCo model of the paper's robot driven by servo pulses (docs/twin.md).
# Debian's mujocoConfig.cmake (2.2.2-3) names a non-existent /usr/include/libqhull_r/ in its
# imported target, which CMake rejects; find the library and header directly instead.
find_library(GAITLAB_MUJOCO_LIB NAMES mujoco REQUIRED)
find_path(GAITLAB_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
add_library(gaitlab_twin STATIC
  battery.cpp servo_model.cpp five_bar_pose.cpp model_builder.cpp twin.cpp)
target_include_directories(gaitlab_twin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# gaitlab_fw_core carries the firmware world's -fno-exceptions -fno-rtti as INTERFACE options;
# the twin is host code that throws, so it takes the core's headers and archive without them.
get_target_property(GAITLAB_FW_CORE_INCLUDES gaitlab_fw_core INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(gaitlab_twin PUBLIC ${GAITLAB_FW_CORE_INCLUDES})
target_link_libraries(gaitlab_twin PUBLIC gaitlab_fw_core PRIVATE ${GAITLAB_MUJOCO_LIB})
target_include_directories(gaitlab_twin SYSTEM PRIVATE ${GAITLAB_MUJOCO_INCLUDE})
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_twin CACHE INTERNAL "")

add_executable(gaitlab-twin-model export_model.cpp)
target_link_libraries(gaitlab-twin-model PRIVATE gaitlab_twin)
set_target_properties(gaitlab-twin-model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
