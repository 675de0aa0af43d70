# gaitlab_rig: the robot and camera a run uses (`gaitlab train`, `run-gait`, `experiment`), from
# --robot and --camera: a board on a serial port filmed by a webcam (or a video file), or the sim
# world. Both give the trainer a TrialRobot over the serial link (LinkTrialRobot) and a PoseStream.
find_package(nlohmann_json REQUIRED)
add_library(gaitlab_rig STATIC link_trial_robot.cpp rig.cpp link_probe.cpp camera_feed.cpp rig_setup.cpp arena_keeping.cpp)
target_include_directories(gaitlab_rig PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_rig PUBLIC gaitlab_link gaitlab_trainer gaitlab_config gaitlab_vision nlohmann_json::nlohmann_json)
target_compile_definitions(gaitlab_rig PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET gaitlab_simworld)
  target_link_libraries(gaitlab_rig PUBLIC gaitlab_simworld)
  target_sources(gaitlab_rig PRIVATE sim_assistance.cpp)
  target_compile_definitions(gaitlab_rig PRIVATE GAITLAB_HAVE_SIMWORLD=1)
endif()
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_rig CACHE INTERNAL "")
