# gaitlab_session: the training session as `gaitlab train` and `gaitlab experiment` handle it:
# the command-line overrides of its session file (--seed, --generations).
find_package(tomlplusplus REQUIRED)
add_library(gaitlab_session STATIC session_overrides.cpp)
target_include_directories(gaitlab_session PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(gaitlab_session PUBLIC tomlplusplus::tomlplusplus)
target_compile_options(gaitlab_session PRIVATE -Wall -Wextra)
set(GAITLAB_HOST_LIBS ${GAITLAB_HOST_LIBS} gaitlab_session CACHE INTERNAL "")
