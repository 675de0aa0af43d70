# The host link (host/link) against the real firmware in gaitlab-emu over a pty, with line
# faults injected, board resets, a silent port and an incompatible device.
gaitlab_add_suite(link LIBS gaitlab_link gaitlab_protocol)
target_compile_definitions(test_link PRIVATE GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
target_include_directories(test_link PRIVATE ${PROJECT_SOURCE_DIR}/tests/emulator)
add_dependencies(test_link gaitlab-emu)
