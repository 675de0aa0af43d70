add_executable(twin_bench twin_bench.cpp)
target_link_libraries(twin_bench PRIVATE gaitlab_twin)
set_target_properties(twin_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
