# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DFAPBAYES_FUZZ=ON
# and run e.g. build-fuzz/tests/fuzz/fuzz_pts tests/fuzz/corpus/pts -max_total_time=600
set(FAPBAYES_FUZZ_TARGETS ckplus pts openface imglab fp manifest model fap script faptable landmarks)
set(index 1)
foreach(name IN LISTS FAPBAYES_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_parsers.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE FUZZ_TARGET=${index})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE fapbayes_lib)
  math(EXPR index "${index} + 1")
endforeach()
