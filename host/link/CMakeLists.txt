# The host side of the serial protocol: Boost.Asio port I/O (works on real ports and on the
# emulator's pseudo-terminal), libserialport to list ports and find the board by USB VID/PID.
find_package(Boost REQUIRED COMPONENTS system)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
add_library(gaitlab_link STATIC serial_stream.cpp client.cpp port_list.cpp hello_json.cpp)
target_include_directories(gaitlab_link PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_link PUBLIC gaitlab_protocol Boost::system PkgConfig::SERIALPORT nlohmann_json::nlohmann_json pthread)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_link CACHE INTERNAL "")
