# gaitlab_session: the training session as `gaitlab train`, `experiment` and `report` handle it:
# the command-line overrides of its session file (--seed, --generations), the run of a session
# directory to its end with its outputs (trials.csv, report.html), and the state of a session
# directory. The robot and pose stream come in as interfaces (the CLI builds them with gaitlab_rig).
find_package(tomlplusplus REQUIRED)
add_library(gaitlab_session STATIC session_overrides.cpp run_session.cpp control_file.cpp status_file.cpp notifier.cpp)
target_include_directories(gaitlab_session PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_session PUBLIC gaitlab_report gaitlab_trainer tomlplusplus::tomlplusplus)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_session CACHE INTERNAL "")
