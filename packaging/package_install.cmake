# The Debian package as installed (issue 11, "Packaging"): cmake -DCPACK=<cpack> -DDPKG_DEB=<dpkg-deb>
# -DBUILD_DIR=<build tree> -DWORK=<dir> -DVERSION=<x.y.z> -P package_install.cmake
# Builds the package with CPack, checks its control fields, unpacks it with dpkg-deb into a temporary root,
# checks the installed files (binaries, desktop entry, icon, systems, examples) and that no binary points
# into the build tree, then runs the installed ambstudio-cli without a display: a simulation of a bundled
# system, one of an installed system file, and one figure export.
cmake_minimum_required(VERSION 3.25)
if(NOT DPKG_DEB)
  message(FATAL_ERROR "dpkg-deb not found (package dpkg)")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

execute_process(COMMAND ${CPACK} -G DEB -B ${WORK} WORKING_DIRECTORY ${BUILD_DIR}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
file(GLOB debs ${WORK}/*.deb)
list(LENGTH debs count)
if(NOT rc EQUAL 0 OR NOT count EQUAL 1)
  message(FATAL_ERROR "cpack -G DEB exited with ${rc} and made ${count} package(s): ${out} ${err}")
endif()
list(GET debs 0 deb)
message(STATUS "package: ${deb}")

# Control fields: version from the project, section, maintainer, and the dependencies dpkg-shlibdeps found.
foreach(field Package Version Section Maintainer Depends)
  execute_process(COMMAND ${DPKG_DEB} -f ${deb} ${field} OUTPUT_VARIABLE value OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR value STREQUAL "")
    message(FATAL_ERROR "the package has no ${field} field")
  endif()
  set(control_${field} "${value}")
endforeach()
if(NOT control_Package STREQUAL "ambstudio" OR NOT control_Version STREQUAL VERSION OR NOT control_Section STREQUAL "science")
  message(FATAL_ERROR "control: Package '${control_Package}', Version '${control_Version}' (expected ${VERSION}), "
                      "Section '${control_Section}' (expected science)")
endif()
foreach(library libqt5widgets5 libqwt-qt5 libosmesa6 libc6)
  if(NOT control_Depends MATCHES "${library}")
    message(FATAL_ERROR "Depends lacks ${library}: ${control_Depends}")
  endif()
endforeach()

set(root ${WORK}/root)
execute_process(COMMAND ${DPKG_DEB} -x ${deb} ${root} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dpkg-deb -x exited with ${rc}: ${err}")
endif()
foreach(file bin/ambstudio bin/ambstudio-cli share/applications/ambstudio.desktop
             share/icons/hicolor/scalable/apps/ambstudio.svg share/ambstudio/systems/sensed.json
             share/ambstudio/systems/self_sensing.json share/ambstudio/examples/appendix_c_plant.json)
  if(NOT EXISTS ${root}/usr/${file})
    message(FATAL_ERROR "the package lacks /usr/${file}")
  endif()
endforeach()
file(STRINGS ${root}/usr/share/applications/ambstudio.desktop desktop)
foreach(line "Exec=ambstudio %F" "Icon=ambstudio" "Type=Application")
  if(NOT line IN_LIST desktop)
    message(FATAL_ERROR "the desktop entry lacks '${line}'")
  endif()
endforeach()
file(READ ${root}/usr/share/icons/hicolor/scalable/apps/ambstudio.svg icon)
if(NOT icon MATCHES "<svg")
  message(FATAL_ERROR "the icon is not an SVG image")
endif()

# Installed binaries must not load anything from the build tree (RUNPATH/RPATH) and must not be dynamic
# against the engine's libraries (static).
find_program(READELF readelf)
foreach(binary ambstudio ambstudio-cli)
  if(READELF)
    execute_process(COMMAND ${READELF} -d ${root}/usr/bin/${binary} OUTPUT_VARIABLE dynamic)
    if(dynamic MATCHES "R(UN)?PATH" OR dynamic MATCHES "ambstudio_")
      message(FATAL_ERROR "${binary} has a RUNPATH or needs an engine library: ${dynamic}")
    endif()
  endif()
endforeach()

# The installed command line, no display, nothing from the build tree.
set(cli ${root}/usr/bin/ambstudio-cli)
set(no_display ${CMAKE_COMMAND} -E env --unset=QT_QPA_PLATFORM --unset=DISPLAY --unset=WAYLAND_DISPLAY)
function(run_cli what)
  execute_process(COMMAND ${no_display} ${cli} --json ${ARGN} WORKING_DIRECTORY ${WORK}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  string(JSON ok ERROR_VARIABLE json_error GET "${out}" ok)
  if(NOT rc EQUAL 0 OR json_error OR NOT ok)
    message(FATAL_ERROR "installed ambstudio-cli ${what} exited with ${rc}: ${out} ${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run_cli("simulate (bundled)" simulate --system self_sensing --duration 0.01)
string(JSON levitated ERROR_VARIABLE json_error GET "${out}" levitated)
if(json_error)
  message(FATAL_ERROR "the simulation summary has no 'levitated': ${out}")
endif()
run_cli("simulate (installed system file)" simulate --system ${root}/usr/share/ambstudio/systems/sensed.json --duration 0.01)
run_cli("figure force-surface" figure force-surface --system self_sensing --width 400 --height 300 --out ${WORK}/surface.png)
file(READ ${WORK}/surface.png signature LIMIT 8 HEX)
file(SIZE ${WORK}/surface.png size)
if(NOT signature STREQUAL "89504e470d0a1a0a" OR size LESS 2000)
  message(FATAL_ERROR "surface.png is not a PNG image of some content (${size} bytes, starts ${signature})")
endif()
message(STATUS "package_install: ${control_Version}, Depends: ${control_Depends}; installed CLI simulated "
               "(levitated ${levitated}) and drew a ${size}-byte PNG")
