# gaitlab_config: the robot description file and the session file (TOML), with errors naming
# file, line and key. The robot file starts from the firmware core's defaults (gaitlab_fw_core).
find_package(tomlplusplus REQUIRED)
add_library(gaitlab_config STATIC
  toml_reader.cpp session_file.cpp sim_faults_file.cpp robot_file.cpp named_gaits.cpp homing_settings.cpp)
target_include_directories(gaitlab_config PUBLIC ${PROJECT_SOURCE_DIR}/host)
# gaitlab_fw_core keeps the firmware world's -fno-exceptions/-fno-rtti flags PRIVATE, so linking
# it brings only its headers (and the protocol's) and object code into host code.
target_link_libraries(gaitlab_config PUBLIC tomlplusplus::tomlplusplus gaitlab_fw_core)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_config CACHE INTERNAL "")
