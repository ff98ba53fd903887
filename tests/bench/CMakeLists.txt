# Benchmarks: built with the project, not run by ctest (run them by hand).
add_executable(detect_bench detect_bench.cpp)
target_link_libraries(detect_bench PRIVATE fapbayes_detect fapbayes_warnings dlib::dlib)
target_compile_definitions(detect_bench PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(benchmark REQUIRED)
add_executable(pipeline_bench pipeline_bench.cpp)
target_link_libraries(pipeline_bench PRIVATE fapbayes_lib fapbayes_warnings benchmark::benchmark)
target_compile_definitions(pipeline_bench PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fapcsv_bench fapcsv_bench.cpp)
target_link_libraries(fapcsv_bench PRIVATE fapbayes_lib fapbayes_warnings)

add_executable(peak_rss peak_rss.cpp)

add_executable(video_bench video_bench.cpp)
target_link_libraries(video_bench PRIVATE fapbayes_lib fapbayes_detect fapbayes_track fapbayes_warnings opencv_core opencv_imgproc)
target_include_directories(video_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(video_bench PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
