find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian's python3-sklearn installs for the system interpreter. (Its own
# name: FAPBAYES_PYTHON is the module's ON/OFF/AUTO switch, whose cached
# "AUTO" once stood in for the interpreter and skipped every comparison.)
find_program(FAPBAYES_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FAPBAYES_TEST_PYTHON)
  set(FAPBAYES_TEST_PYTHON python3)
endif()
include(GoogleTest)

# The tests of the stages that need neither OpenCV nor dlib nor Boost
# (classifier, model, measurement, specification, text): their own
# executable, linking only those stages, so they build and run on their own.
set(FAPBAYES_CORE_TESTS model_test.cpp naive_bayes_test.cpp shared_covariance_test.cpp measure_test.cpp spec_test.cpp labels_test.cpp
    classifier_behaviour_test.cpp class_conditional_test.cpp regularized_test.cpp text_test.cpp)
add_executable(fapbayes_core_tests ${FAPBAYES_CORE_TESTS} test_util.cpp)
target_include_directories(fapbayes_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fapbayes_core_tests PRIVATE fapbayes_classify fapbayes_synth fapbayes_measure fapbayes_model fapbayes_warnings nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(fapbayes_core_tests PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FAPBAYES_PYTHON="${FAPBAYES_TEST_PYTHON}")
gtest_discover_tests(fapbayes_core_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
# ... and the build says so: the executable links no OpenCV, dlib or Boost library.
add_test(NAME Layout.CoreTestsLinkNoOpenCvDlibOrBoost
         COMMAND sh -c "ldd \"$<TARGET_FILE:fapbayes_core_tests>\" | grep -E 'opencv|dlib|boost' && exit 1 || exit 0")

file(GLOB FAPBAYES_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
list(TRANSFORM FAPBAYES_CORE_TESTS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM FAPBAYES_TEST_SOURCES ${FAPBAYES_CORE_TESTS})
list(APPEND FAPBAYES_TEST_SOURCES test_util.cpp test_cli_util.cpp)
# The tests link the CLI's commands (the fapbayes_cli library), so that the CLI
# runs in-process with string streams.
add_executable(fapbayes_tests ${FAPBAYES_TEST_SOURCES})
target_include_directories(fapbayes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fapbayes_tests PRIVATE fapbayes_cli fapbayes_warnings nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs GTest::gtest_main)
target_include_directories(fapbayes_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(fapbayes_tests PRIVATE
  FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FAPBAYES_BINARY="$<TARGET_FILE:fapbayes>"
  FAPBAYES_PYTHON="${FAPBAYES_TEST_PYTHON}")
if(FAPBAYES_SANITIZE)
  target_compile_definitions(fapbayes_tests PRIVATE FAPBAYES_SANITIZED)
endif()
add_dependencies(fapbayes_tests fapbayes)
gtest_discover_tests(fapbayes_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# Allocations per row: its own program, whose global operator new counts.
add_executable(fapbayes_alloc_tests alloc/allocation_test.cpp test_util.cpp test_cli_util.cpp)
target_include_directories(fapbayes_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fapbayes_alloc_tests PRIVATE fapbayes_cli fapbayes_warnings nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(fapbayes_alloc_tests PRIVATE FAPBAYES_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FAPBAYES_BINARY="$<TARGET_FILE:fapbayes>"
                                                        FAPBAYES_PYTHON="${FAPBAYES_TEST_PYTHON}")
gtest_discover_tests(fapbayes_alloc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# The README's three commands run as written and print the figures it gives.
add_test(NAME Readme.TheThreeCommandsRunAndPrintTheirFigures COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples.sh $<TARGET_FILE:fapbayes> ${PROJECT_SOURCE_DIR})

# Every mutation of tests/mutation/ still applies (a refactoring that moved
# or rewrote its line would otherwise leave the mistake untried).
add_test(NAME Mutation.EveryMistakeStillAppliesExactlyOnce COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutation/run --check)

# The installed CLI (cmake --install into a scratch root) reads the models,
# data and modules installed beside it.
add_test(NAME Install.TheCliReadsWhatIsInstalledBesideIt COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_cli_check.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# The Python module's tests (pytest, Debian's python3-pytest), one ctest per
# file, importing the package from the build tree. Under the sanitizers the
# interpreter is not instrumented: the sanitizer runtimes are preloaded, and
# leaks (the interpreter's own, at exit) are not checked.
if(FAPBAYES_PYTHON_BUILT)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "FAPBAYES_CLI=$<TARGET_FILE:fapbayes>" "PYTHONDONTWRITEBYTECODE=1")
  if(FAPBAYES_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_env "LD_PRELOAD=${asan}:${ubsan}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME Python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${python_env}")
  endforeach()
  if(NOT FAPBAYES_SANITIZE)
    add_test(NAME Python.InstallIntoSitePackages COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/install_check.sh ${PROJECT_BINARY_DIR} ${Python_EXECUTABLE}
                                                         ${PROJECT_SOURCE_DIR})
  endif()
endif()
