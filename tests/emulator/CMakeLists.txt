# gaitlab_link: test_client_steering.cpp drives gaitlab-emu with the host's link client.
gaitlab_add_suite(emulator LIBS gaitlab_emu $<LINK_ONLY:gaitlab_protocol> gaitlab_link)
# test_emu_program.cpp drives the gaitlab-emu program itself.
add_dependencies(test_emulator gaitlab-emu)
target_compile_definitions(test_emulator PRIVATE GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
# The conformance session reads docs/protocol.md's state table with the firmware suite's reader and
# builds its frames with the protocol suite's frame_helpers.h.
target_include_directories(test_emulator PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware ${PROJECT_SOURCE_DIR}/tests/protocol)
