cmake_minimum_required(VERSION 3.18)
project(fapbayes VERSION 0.1.0 LANGUAGES CXX)

# fapbayes: recognition and synthesis of facial expressions of emotion through
# MPEG-4 Facial Animation Parameters. One library holds all logic; the CLI
# (cli/) and the tests (tests/) link it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O3 -DNDEBUG with CMake's defaults; dlib's shape predictor
# gains most from -march=native, so that is the default build. Portable
# binaries (for a cluster of mixed CPUs): -DFAPBAYES_NATIVE=OFF. AVX-512 is
# left out: GCC 12's AVX-512 intrinsics make Eigen's code warn falsely
# (-Wmaybe-uninitialized in avx512fintrin.h, GCC bug 105593), and neither
# Eigen's small fixed-size work nor dlib's SIMD gains from it here.
option(FAPBAYES_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(FAPBAYES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FAPBAYES_BUILD_TESTS "Build the tests" ON)
# libFuzzer targets for every parser (needs clang): only the library and the fuzzers are built.
option(FAPBAYES_FUZZ "Build the libFuzzer targets (clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)

add_library(fapbayes_warnings INTERFACE)
target_compile_options(fapbayes_warnings INTERFACE -Wall -Wextra)
if(FAPBAYES_NATIVE)
  target_compile_options(fapbayes_warnings INTERFACE -march=native -mno-avx512f)
endif()
if(FAPBAYES_FUZZ)
  target_compile_options(fapbayes_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(FAPBAYES_SANITIZE)
  target_compile_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fapbayes_warnings INTERFACE -fsanitize=address,undefined)
endif()

# OpenCV's imgcodecs lives in a module loaded on first use (src/codec/codec.hpp
# says why): the library and the CLI link only core and imgproc.
add_library(fapbayes_codecs MODULE src/codec/module/codec_module.cpp)
target_include_directories(fapbayes_codecs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(fapbayes_codecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fapbayes_codecs PRIVATE fapbayes_warnings opencv_core opencv_imgcodecs)

file(GLOB FAPBAYES_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/codec/*.cpp src/mpeg4/*.cpp src/landmarks/*.cpp src/measure/*.cpp
  src/model/*.cpp src/classify/*.cpp src/synth/*.cpp src/eval/*.cpp src/plot/*.cpp)
add_library(fapbayes_lib STATIC ${FAPBAYES_CORE_SOURCES})
target_include_directories(fapbayes_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fapbayes_lib
  PUBLIC Eigen3::Eigen
  PRIVATE fapbayes_warnings nlohmann_json::nlohmann_json pugixml::pugixml opencv_core opencv_imgproc Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(fapbayes_lib SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
add_dependencies(fapbayes_lib fapbayes_codecs)
# Where the shipped data (data/neutral-face.csv) and models are found by default.
target_compile_definitions(fapbayes_lib PRIVATE
  FAPBAYES_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FAPBAYES_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  FAPBAYES_CODECS_MODULE="$<TARGET_FILE:fapbayes_codecs>")
target_compile_options(fapbayes_lib PUBLIC $<$<BOOL:${FAPBAYES_NATIVE}>:-march=native -mno-avx512f>)

if(FAPBAYES_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# The detection stage: the only code that includes dlib.
find_package(dlib REQUIRED)
file(GLOB FAPBAYES_DETECT_SOURCES CONFIGURE_DEPENDS src/detect/*.cpp)
add_library(fapbayes_detect STATIC ${FAPBAYES_DETECT_SOURCES})
target_link_libraries(fapbayes_detect PUBLIC fapbayes_lib opencv_core opencv_imgproc PRIVATE fapbayes_warnings dlib::dlib Threads::Threads)
target_include_directories(fapbayes_detect SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

file(GLOB FAPBAYES_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(fapbayes ${FAPBAYES_CLI_SOURCES})
target_link_libraries(fapbayes PRIVATE fapbayes_lib fapbayes_detect fapbayes_warnings Boost::program_options)

if(FAPBAYES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/bench)
endif()
