# Benchmarks: built with the project, not run by ctest (run them by hand).
add_executable(detect_bench detect_bench.cpp)
target_link_libraries(detect_bench PRIVATE fapbayes_detect fapbayes_warnings dlib::dlib)
target_compile_definitions(detect_bench PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
