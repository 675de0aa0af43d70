# Composes the parts into runnable sessions: the trainer's TrialRobot over the serial link, the
# robot/camera choice of `gaitlab train` and `run-gait` (a port or the sim world; a webcam, a
# file or the virtual camera), and the HTML report.
add_library(gaitlab_session STATIC link_trial_robot.cpp)
target_include_directories(gaitlab_session PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_session PUBLIC gaitlab_link gaitlab_trainer gaitlab_config)
target_compile_options(gaitlab_session PRIVATE -Wall -Wextra)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_session CACHE INTERNAL "")
