find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian's python3-sklearn installs for the system interpreter.
find_program(FAPBAYES_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FAPBAYES_PYTHON)
  set(FAPBAYES_PYTHON python3)
endif()
include(GoogleTest)

file(GLOB FAPBAYES_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp test_util.cpp)
# The CLI's command files are compiled into the tests too, so that the CLI
# runs in-process with string streams.
file(GLOB FAPBAYES_CLI_COMMANDS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
list(FILTER FAPBAYES_CLI_COMMANDS EXCLUDE REGEX "/main\\.cpp$")
add_executable(fapbayes_tests ${FAPBAYES_TEST_SOURCES} ${FAPBAYES_CLI_COMMANDS})
target_include_directories(fapbayes_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fapbayes_tests PRIVATE fapbayes_lib fapbayes_detect fapbayes_warnings Boost::program_options nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs GTest::gtest_main)
target_include_directories(fapbayes_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(fapbayes_tests PRIVATE
  FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FAPBAYES_BINARY="$<TARGET_FILE:fapbayes>"
  FAPBAYES_PYTHON="${FAPBAYES_PYTHON}")
if(FAPBAYES_SANITIZE)
  target_compile_definitions(fapbayes_tests PRIVATE FAPBAYES_SANITIZED)
endif()
add_dependencies(fapbayes_tests fapbayes)
gtest_discover_tests(fapbayes_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
