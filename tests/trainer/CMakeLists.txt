gaitlab_add_suite(trainer LIBS gaitlab_trainer)
# The kill/resume helper (own main, so it lives in helper/ outside the suite's glob).
add_executable(trainer_session_sim helper/session_sim_main.cpp)
target_link_libraries(trainer_session_sim PRIVATE gaitlab_trainer)
add_dependencies(test_trainer trainer_session_sim)
target_compile_definitions(test_trainer PRIVATE SESSION_SIM_EXE="$<TARGET_FILE:trainer_session_sim>")
