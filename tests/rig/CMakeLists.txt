# The rigs as a user runs them: gaitlab train / run-gait against the sim world (the emulated
# firmware driving the MuJoCo twin, filmed by the virtual camera), through the gaitlab program.
# SERIAL: the LinkTrialRobot and LinkProbe tests run gaitlab-emu in real time with a wall-clock
# client (as a real board), and one of them failed once beside other tests on 2 cores.
gaitlab_add_suite(rig SERIAL LIBS gaitlab_rig)
target_compile_definitions(test_rig PRIVATE GAITLAB_EXE="$<TARGET_FILE:gaitlab>")
target_include_directories(test_rig PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(test_rig gaitlab)
# LinkTrialRobot against the real firmware in gaitlab-emu.
target_compile_definitions(test_rig PRIVATE GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
target_include_directories(test_rig PRIVATE ${PROJECT_SOURCE_DIR}/tests/emulator)
add_dependencies(test_rig gaitlab-emu)
