cmake_minimum_required(VERSION 3.18)
project(fapbayes VERSION 0.1.0 LANGUAGES CXX)

# fapbayes: recognition and synthesis of facial expressions of emotion through
# MPEG-4 Facial Animation Parameters. One library per pipeline stage holds
# the logic (below); the CLI (cli/) and the tests (tests/) link them.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O3 -DNDEBUG with CMake's defaults. The default build is
# portable (any x86-64: what an install should be); -DFAPBAYES_NATIVE=ON
# optimises for this machine's CPU (the README's commands, the benchmarks'
# figures: dlib's shape predictor and the batch kernels gain most). AVX-512 is
# left out: GCC 12's AVX-512 intrinsics make Eigen's code warn falsely
# (-Wmaybe-uninitialized in avx512fintrin.h, GCC bug 105593), and neither
# Eigen's small fixed-size work nor dlib's SIMD gains from it here.
option(FAPBAYES_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(FAPBAYES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FAPBAYES_BUILD_TESTS "Build the tests" ON)
# libFuzzer targets for every parser (needs clang): only the library and the fuzzers are built.
option(FAPBAYES_FUZZ "Build the libFuzzer targets (clang)" OFF)

# The stages also link into the Python module, a shared library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(FAPBAYES_PYTHON AUTO CACHE STRING "Build the Python module: ON, OFF, or AUTO (when pybind11 and Python's headers are found)")
set_property(CACHE FAPBAYES_PYTHON PROPERTY STRINGS ON OFF AUTO)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Threads REQUIRED)

add_library(fapbayes_warnings INTERFACE)
target_compile_options(fapbayes_warnings INTERFACE -Wall -Wextra)
if(FAPBAYES_FUZZ)
  target_compile_options(fapbayes_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(FAPBAYES_SANITIZE)
  target_compile_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One static library per pipeline stage (src/<stage>/), linking only what
# the stage needs. A stage sees the headers of the stages it links and no
# others: each target exports an include folder holding only a link to its
# own src/<stage>, so `#include "detect/detect.hpp"` in a stage that does not
# link fapbayes_detect fails to compile. The direction of the house
# (core <- mpeg4 <- landmarks <- measure, model <- classify, ... <- eval) is
# checked by the compiler.
function(fapbayes_stage stage)
  cmake_parse_arguments(S "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  add_library(fapbayes_${stage} STATIC ${sources})
  set(include_dir ${CMAKE_CURRENT_BINARY_DIR}/stage-include/${stage})
  file(MAKE_DIRECTORY ${include_dir})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage} ${include_dir}/${stage} SYMBOLIC)
  target_include_directories(fapbayes_${stage} PUBLIC ${include_dir})
  target_link_libraries(fapbayes_${stage} PUBLIC ${S_PUBLIC} PRIVATE fapbayes_warnings ${S_PRIVATE})
endfunction()

fapbayes_stage(core PRIVATE Threads::Threads)
# fast_float (Debian's libfast-float-dev, header-only): numbers parsed as std::from_chars does, faster (core/text.hpp).
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)
target_include_directories(fapbayes_core SYSTEM PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
# The version: the project's, and the commit when built from a git checkout
# (configure depends on .git/logs/HEAD, so a new commit re-runs it).
set(FAPBAYES_VERSION_STRING "${PROJECT_VERSION}")
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short HEAD WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
                    OUTPUT_VARIABLE FAPBAYES_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_status)
    if(git_status EQUAL 0 AND FAPBAYES_GIT_COMMIT)
      set(FAPBAYES_VERSION_STRING "${PROJECT_VERSION} (git ${FAPBAYES_GIT_COMMIT})")
    endif()
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git/logs/HEAD")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/.git/logs/HEAD")
  endif()
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/core/version.cpp PROPERTIES COMPILE_DEFINITIONS "FAPBAYES_VERSION=\"${FAPBAYES_VERSION_STRING}\"")
# The CPU flags, set once and PUBLIC: every stage links core, and every
# translation unit that uses Eigen types must agree on them (Eigen's
# alignment depends on AVX: a matrix allocated in a -march=native library
# and freed in code built without it is a bad free, seen in the fuzz build).
if(FAPBAYES_NATIVE)
  target_compile_options(fapbayes_core PUBLIC -march=native -mno-avx512f)
endif()
fapbayes_stage(mpeg4 PUBLIC fapbayes_core)
fapbayes_stage(landmarks PUBLIC fapbayes_mpeg4 fapbayes_core Eigen3::Eigen PRIVATE pugixml::pugixml Threads::Threads)
fapbayes_stage(measure PUBLIC fapbayes_landmarks fapbayes_mpeg4 fapbayes_core Eigen3::Eigen)
fapbayes_stage(model PUBLIC fapbayes_mpeg4 fapbayes_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
fapbayes_stage(classify PUBLIC fapbayes_model fapbayes_core Eigen3::Eigen)
fapbayes_stage(synth PUBLIC fapbayes_measure fapbayes_landmarks fapbayes_model fapbayes_mpeg4 fapbayes_core Eigen3::Eigen)
# OpenCV's imgcodecs lives in a module loaded on first use (src/codec/codec.hpp
# says why): the stages and the CLI link only core and imgproc.
fapbayes_stage(codec PUBLIC fapbayes_core opencv_core PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(fapbayes_codec SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
fapbayes_stage(plot PUBLIC fapbayes_core Eigen3::Eigen PRIVATE fapbayes_codec opencv_core opencv_imgproc)
target_include_directories(fapbayes_plot SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
fapbayes_stage(timeline PUBLIC fapbayes_classify fapbayes_measure fapbayes_landmarks fapbayes_model fapbayes_mpeg4 fapbayes_core Eigen3::Eigen)
fapbayes_stage(eval PUBLIC fapbayes_classify fapbayes_measure fapbayes_model fapbayes_plot fapbayes_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
# Where the shipped data (data/neutral-face.csv), models and the codec module are found by default.
# (An installed binary finds its own copies first: core/paths.hpp.)
target_compile_definitions(fapbayes_measure PRIVATE FAPBAYES_SOURCE_TREE="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(fapbayes_model PRIVATE FAPBAYES_SOURCE_TREE="${CMAKE_CURRENT_SOURCE_DIR}")

add_library(fapbayes_codecs MODULE src/codec/module/codec_module.cpp)
target_include_directories(fapbayes_codecs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/stage-include/codec)
target_include_directories(fapbayes_codecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# libjpeg directly as well: OpenCV's decoder hides libjpeg's warnings about damaged data (codec_module.cpp).
find_package(JPEG REQUIRED)
target_link_libraries(fapbayes_codecs PRIVATE fapbayes_warnings opencv_core opencv_imgcodecs JPEG::JPEG)
target_compile_definitions(fapbayes_codec PRIVATE FAPBAYES_CODECS_MODULE="$<TARGET_FILE:fapbayes_codecs>")
add_dependencies(fapbayes_codec fapbayes_codecs)
# Video files and cameras (OpenCV's videoio, which brings FFmpeg and GStreamer): a module of its own, loaded on first use.
add_library(fapbayes_video MODULE src/codec/module/video_module.cpp)
target_include_directories(fapbayes_video PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/stage-include/codec)
target_include_directories(fapbayes_video SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fapbayes_video PRIVATE fapbayes_warnings opencv_core opencv_videoio)
target_compile_definitions(fapbayes_codec PRIVATE FAPBAYES_VIDEO_MODULE="$<TARGET_FILE:fapbayes_video>")
add_dependencies(fapbayes_codec fapbayes_video)

# Every stage but detection, for the fuzz targets, benchmarks and tests that use several.
add_library(fapbayes_lib INTERFACE)
target_link_libraries(fapbayes_lib INTERFACE fapbayes_eval fapbayes_timeline fapbayes_synth fapbayes_classify fapbayes_measure fapbayes_landmarks fapbayes_model
                                             fapbayes_plot fapbayes_codec fapbayes_mpeg4 fapbayes_core)

if(FAPBAYES_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# The detection stage: the only code that includes dlib.
find_package(dlib REQUIRED)
fapbayes_stage(detect PUBLIC fapbayes_landmarks fapbayes_codec fapbayes_mpeg4 fapbayes_core opencv_core PRIVATE opencv_imgproc dlib::dlib Threads::Threads)
# Faces tracked through videos and image frames into the timeline's sequences.
fapbayes_stage(track PUBLIC fapbayes_timeline fapbayes_detect fapbayes_codec fapbayes_landmarks fapbayes_mpeg4 fapbayes_core opencv_core)
# Timelines drawn over their frames (a video file).
fapbayes_stage(render PUBLIC fapbayes_timeline fapbayes_detect fapbayes_landmarks fapbayes_core opencv_core PRIVATE fapbayes_codec fapbayes_mpeg4 opencv_imgproc)

# The subcommands, compiled once: the executable and the tests (which run the CLI in process) link them.
file(GLOB FAPBAYES_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
list(FILTER FAPBAYES_CLI_SOURCES EXCLUDE REGEX "/main\\.cpp$")
add_library(fapbayes_cli STATIC ${FAPBAYES_CLI_SOURCES})
target_include_directories(fapbayes_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(fapbayes_cli PUBLIC fapbayes_lib fapbayes_detect fapbayes_track fapbayes_render Boost::program_options PRIVATE fapbayes_warnings)
add_executable(fapbayes cli/main.cpp)
target_link_libraries(fapbayes PRIVATE fapbayes_cli fapbayes_warnings)
# cmake --install: the CLI, its modules, the shipped models and the mean face
# (the layout core/paths.hpp looks in; relocatable: nothing absolute).
install(TARGETS fapbayes RUNTIME DESTINATION bin COMPONENT cli)
install(TARGETS fapbayes_codecs fapbayes_video LIBRARY DESTINATION lib/fapbayes COMPONENT cli)
install(FILES models/ckplus.json models/ckplus-mean-neutral.json models/ckplus-strong.json models/paper-table2.json DESTINATION share/fapbayes/models COMPONENT cli)
install(FILES data/neutral-face.csv data/neutral-face-modes.csv DESTINATION share/fapbayes/data COMPONENT cli)

# The Python module (src/python/): pybind11 for Debian's python3 (the
# interpreter that has Debian's numpy and scikit-learn), unless
# -DPython_EXECUTABLE=... says otherwise.
set(FAPBAYES_PYTHON_BUILT OFF)
if(NOT FAPBAYES_PYTHON STREQUAL "OFF")
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(python_required)
  if(FAPBAYES_PYTHON STREQUAL "ON")
    set(python_required REQUIRED)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module ${python_required})
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG ${python_required})
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(src/python)
    set(FAPBAYES_PYTHON_BUILT ON)
  else()
    message(STATUS "fapbayes: the Python module is not built (it needs pybind11-dev and python3-dev)")
  endif()
endif()

if(FAPBAYES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/bench)
endif()
