# gaitlab_simworld: the emulated firmware driving the physics twin, seen by the virtual camera
# and tracked by the real vision pipeline, behind a pty the host's link code talks to
# (`gaitlab train --robot sim --camera sim`). See docs/simworld.md.
find_package(Threads REQUIRED)
add_library(gaitlab_simworld STATIC
  sim_world.cpp lockstep_loop.cpp lockstep_link.cpp host_guard.cpp experimenter.cpp fault_injector.cpp vision_pipeline.cpp pose_queue.cpp frame_delivery.cpp sim_stats.cpp)
target_include_directories(gaitlab_simworld PUBLIC ${PROJECT_SOURCE_DIR}/host)
# gaitlab_emu (host C++20) brings the firmware core and protocol as LINK_ONLY with their headers.
target_link_libraries(gaitlab_simworld PUBLIC gaitlab_emu gaitlab_twin gaitlab_vision gaitlab_link Threads::Threads)
target_compile_definitions(gaitlab_simworld PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_simworld CACHE INTERNAL "")
