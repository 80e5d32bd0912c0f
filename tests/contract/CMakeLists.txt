# The command-line contract (../shared/DESIGN.md, issue 10): the real ambstudio-cli run as a subprocess, from a
# table of cases (cases.txt), the --set sweep over every system key, a full disk (LD_PRELOAD shim) and
# SIGINT/SIGTERM. Scratch directories under this build directory. See README.md here.
find_package(nlohmann_json 3.10 REQUIRED)

add_library(contract_enospc_shim MODULE enospc_shim.c)
target_link_libraries(contract_enospc_shim PRIVATE ${CMAKE_DL_LIBS} pthread)
# The shim is preloaded into the CLI: no sanitizer runtime of its own.
target_compile_options(contract_enospc_shim PRIVATE -fno-sanitize=all)
target_link_options(contract_enospc_shim PRIVATE -fno-sanitize=all)

add_executable(contract_tests test_main.cpp harness.cpp case_table.cpp evaluate.cpp test_cli_contract.cpp
                              test_fault_injection.cpp)
target_link_libraries(contract_tests PRIVATE ambstudio::amb ambstudio::io nlohmann_json::nlohmann_json GTest::gtest)
add_dependencies(contract_tests ambstudio-cli contract_enospc_shim)

set(contract_args --cli=$<TARGET_FILE:ambstudio-cli> --source=${PROJECT_SOURCE_DIR}
                  --work=${CMAKE_CURRENT_BINARY_DIR}/scratch --shim=$<TARGET_FILE:contract_enospc_shim>)
if(AMBSTUDIO_SANITIZE)
  list(APPEND contract_args --no-memlimit)  # ASan maps terabytes of shadow: no RLIMIT_AS for it
  list(APPEND contract_args --long-run=0.5)  # the signals' runs: ASan is about 10x slower
endif()
if(AMBSTUDIO_ENGINE_ONLY)
  list(APPEND contract_args --no-figures)  # the CLI without Qt (app/CMakeLists.txt)
endif()
add_test(NAME contract_cases COMMAND contract_tests ${contract_args} --gtest_filter=Cases/*:ContractTable.*)
add_test(NAME contract_set_sweep COMMAND contract_tests ${contract_args} --gtest_filter=SetSweep*)
add_test(NAME contract_signals COMMAND contract_tests ${contract_args} --gtest_filter=Signals/Cancel.*)
set(contract_tests_run contract_cases contract_set_sweep contract_signals)
# The full-disk shim is preloaded ahead of the sanitizer runtime, which ASan refuses: release builds only.
if(NOT AMBSTUDIO_SANITIZE)
  add_test(NAME contract_full_disk COMMAND contract_tests ${contract_args} --gtest_filter=Writers/FullDisk.*)
  list(APPEND contract_tests_run contract_full_disk)
endif()
set_tests_properties(${contract_tests_run} PROPERTIES LABELS contract TIMEOUT 600)
