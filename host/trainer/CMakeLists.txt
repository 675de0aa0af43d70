# gaitlab_trainer: the pure host logic of training (spec §5-7): genes, fitness with path
# de-noising, GA operators and generation planning, trial runner, SQLite journal with resume,
# the session loop, CSV export, progress reporting and an analytic robot model for dry runs (AnalyticRobot).
# It consumes host/vision/pose_stream.h (header only) and needs gaitlab_config.
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(gaitlab_trainer STATIC
  plain_number.cpp genes.cpp rng.cpp ga_operators.cpp generation_planner.cpp
  track_csv.cpp path_length.cpp fitness.cpp trial_runner.cpp
  sqlite_db.cpp journal.cpp wall_time.cpp csv_export.cpp progress.cpp session_runner.cpp analytic_robot.cpp session_dir.cpp
  fault_policy.cpp battery_monitor.cpp fault_supervisor.cpp pause_control.cpp
  boundary_guard.cpp travel_model.cpp trial_planner.cpp homing.cpp arena_keeper.cpp assistance.cpp)
target_include_directories(gaitlab_trainer PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_trainer PUBLIC gaitlab_config SQLite::SQLite3 nlohmann_json::nlohmann_json)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_trainer CACHE INTERNAL "")
