gaitlab_add_suite(trainer LIBS gaitlab_trainer)
# The kill/resume helper (own main, so it lives in helper/ outside the suite's glob).
add_executable(trainer_killable_session helper/killable_session_main.cpp)
target_link_libraries(trainer_killable_session PRIVATE gaitlab_trainer)
add_dependencies(test_trainer trainer_killable_session)
target_compile_definitions(test_trainer PRIVATE KILLABLE_SESSION_EXE="$<TARGET_FILE:trainer_killable_session>")
