# amb_find_library(PACKAGE PKGCONFIG_NAME HEADER LIBRARY_NAMES TARGET [PATH_SUFFIXES ...] [PATHS ...])
# Shared body of the Find modules for Debian libraries that ship pkg-config files but no CMake config:
# finds the header and library (pkg-config hints first) and defines an imported target.
function(amb_find_library package pc_name header libnames target)
  cmake_parse_arguments(ARG "" "" "PATH_SUFFIXES;PATHS" ${ARGN})
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(PC_${package} QUIET ${pc_name})
  endif()
  find_path(${package}_INCLUDE_DIR ${header} HINTS ${PC_${package}_INCLUDE_DIRS} PATH_SUFFIXES ${ARG_PATH_SUFFIXES})
  find_library(${package}_LIBRARY NAMES ${libnames} HINTS ${PC_${package}_LIBRARY_DIRS} PATHS ${ARG_PATHS})
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(${package} REQUIRED_VARS ${package}_LIBRARY ${package}_INCLUDE_DIR)
  set(${package}_FOUND ${${package}_FOUND} PARENT_SCOPE)
  if(${package}_FOUND AND NOT TARGET ${target})
    add_library(${target} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(${target} PROPERTIES
      IMPORTED_LOCATION ${${package}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${${package}_INCLUDE_DIR})
  endif()
endfunction()
