# The command line without a display (cmake -DCLI=<ambstudio-cli> -DWORK=<dir> -P cli_headless.cmake):
# `--json simulate` needs no QT_QPA_PLATFORM or X, prints exactly one JSON object on stdout and nothing on
# stderr but its progress; `figure` starts Qt's offscreen platform by itself and prints no platform noise.
file(MAKE_DIRECTORY ${WORK})
set(no_display ${CMAKE_COMMAND} -E env --unset=QT_QPA_PLATFORM --unset=DISPLAY --unset=WAYLAND_DISPLAY)

execute_process(COMMAND ${no_display} ${CLI} --json simulate --duration 0.02 --signals y,ref_y --out ${WORK}/run.csv
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate exited with ${rc}: ${err}")
endif()
string(JSON ok ERROR_VARIABLE json_error GET "${out}" ok)
if(json_error OR NOT ok)
  message(FATAL_ERROR "stdout is not one JSON object with \"ok\": true: ${out} (${json_error})")
endif()
string(STRIP "${out}" stripped)
string(REGEX MATCHALL "\n" lines "${stripped}")
if(lines)
  message(FATAL_ERROR "stdout has more than one line: ${out}")
endif()
string(REGEX REPLACE "simulating [0-9]+ %" "" rest "${err}")
string(REGEX REPLACE "[\r \n]" "" rest "${rest}")
if(NOT rest STREQUAL "")
  message(FATAL_ERROR "stderr holds more than progress: '${err}'")
endif()

execute_process(COMMAND ${no_display} ${CLI} --json figure timeseries --from ${WORK}/run.csv --signals y,ref_y
                        --out ${WORK}/run.png
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/run.png)
  message(FATAL_ERROR "figure exited with ${rc}: ${err}")
endif()
if(NOT err STREQUAL "")
  message(FATAL_ERROR "figure printed on stderr: '${err}'")
endif()
message(STATUS "headless: simulate and figure ran without a display, stdout one JSON object, stderr clean")
