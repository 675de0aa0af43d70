# The gaitlab CLI: one file per subcommand (cmd_*.cpp), each registering itself with the
# registry in command.h. Built from object files so the static registrars are never dropped.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
file(GLOB cmd_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(gaitlab main.cpp ${cmd_srcs})
target_link_libraries(gaitlab PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json ${GAITLAB_HOST_LIBS})
target_compile_definitions(gaitlab PRIVATE GAITLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(gaitlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
