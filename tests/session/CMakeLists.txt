# Sessions as a user runs them: gaitlab train / run-gait against the sim world (the emulated
# firmware driving the MuJoCo twin, filmed by the virtual camera), and the session overrides.
gaitlab_add_suite(session LIBS gaitlab_session)
target_compile_definitions(test_session PRIVATE GAITLAB_EXE="$<TARGET_FILE:gaitlab>")
target_include_directories(test_session PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(test_session gaitlab)
# LinkTrialRobot against the real firmware in gaitlab-emu.
target_compile_definitions(test_session PRIVATE GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
target_include_directories(test_session PRIVATE ${PROJECT_SOURCE_DIR}/tests/emulator)
add_dependencies(test_session gaitlab-emu)
