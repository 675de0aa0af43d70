# gaitlab_report: what a session leaves behind for humans. DIR/report.html of one session (the
# paper's Figs. 6-8: score curves, tracked trajectories over the arena, best gaits, invalid
# trials), DIR/comparison.html of the active/passive experiment over several seeds, and the
# payload robustness re-scoring. Plots are SVG made by gnuplot (Debian gnuplot-nox) run as a
# subprocess without a shell. Needs gaitlab_trainer only: the robot and pose stream come in as
# interfaces (the CLI builds them with gaitlab_rig).
add_library(gaitlab_report STATIC
  analysis.cpp gnuplot.cpp html.cpp report.cpp comparison.cpp robustness.cpp arena_events.cpp)
target_include_directories(gaitlab_report PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_report PUBLIC gaitlab_trainer gaitlab_config)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_report CACHE INTERNAL "")
