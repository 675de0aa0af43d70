gaitlab_add_suite(emulator LIBS gaitlab_emu $<LINK_ONLY:gaitlab_protocol>)
# test_emu_program.cpp drives the gaitlab-emu program itself.
add_dependencies(test_emulator gaitlab-emu)
target_compile_definitions(test_emulator PRIVATE GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
