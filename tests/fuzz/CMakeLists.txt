# Fuzz targets (README.md here). Each fuzz_<target>.cpp defines LLVMFuzzerTestOneInput. With
# AMBSTUDIO_FUZZ (clang) each becomes a libFuzzer executable fuzz_<target>; otherwise it is linked with
# replay_main.cpp into fuzz_replay_<target>, a ctest test that runs it over corpus/<target>/ and
# crashers/<target>/, so that every seed and every crasher found stays a regression test.
set(fuzz_targets csv model system set request excitation_spec excitation_json)

add_library(ambstudio_fuzz_support STATIC fuzz_support.cpp excitation_checks.cpp)
target_link_libraries(ambstudio_fuzz_support PUBLIC ambstudio::amb ambstudio::signals ambstudio::io)

foreach(target IN LISTS fuzz_targets)
  if(AMBSTUDIO_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${target}
             COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/crashers/${target})
  endif()
  target_link_libraries(fuzz_${target} PRIVATE ambstudio_fuzz_support)
endforeach()
