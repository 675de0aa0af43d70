# The gaitlab program as a user runs it: output formats, exit codes, error messages.
find_package(nlohmann_json REQUIRED)
gaitlab_add_suite(cli LIBS gaitlab_fw_core nlohmann_json::nlohmann_json)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_compile_definitions(test_cli PRIVATE GAITLAB_EXE="$<TARGET_FILE:gaitlab>" GAITLAB_EMU_EXE="$<TARGET_FILE:gaitlab-emu>")
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/emulator)
add_dependencies(test_cli gaitlab gaitlab-emu)
