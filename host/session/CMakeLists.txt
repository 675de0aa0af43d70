# Composes the parts into runnable sessions: the trainer's TrialRobot over the serial link, the
# robot/camera choice of `gaitlab train` and `run-gait` (a port or the sim world; a webcam, a
# file or the virtual camera), and the HTML report.
add_library(gaitlab_session STATIC link_trial_robot.cpp run_setup.cpp session_overrides.cpp)
target_include_directories(gaitlab_session PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_session PUBLIC gaitlab_link gaitlab_trainer gaitlab_config gaitlab_vision)
target_compile_definitions(gaitlab_session PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET gaitlab_simworld)
  target_link_libraries(gaitlab_session PUBLIC gaitlab_simworld)
  target_compile_definitions(gaitlab_session PRIVATE GAITLAB_HAVE_SIMWORLD=1)
endif()
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_session CACHE INTERNAL "")
