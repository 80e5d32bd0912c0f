# Finds Qwt for Qt5 (Debian's libqwt-qt5-dev ships no CMake config).
# Defines the imported target Qwt::Qwt.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_QWT QUIET Qt5Qwt6)
endif()
find_path(QWT_INCLUDE_DIR qwt_plot.h HINTS ${PC_QWT_INCLUDE_DIRS} PATH_SUFFIXES qwt qwt-qt5)
find_library(QWT_LIBRARY NAMES qwt-qt5 qwt HINTS ${PC_QWT_LIBRARY_DIRS} PATHS /usr/lib)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Qwt REQUIRED_VARS QWT_LIBRARY QWT_INCLUDE_DIR)
if(Qwt_FOUND AND NOT TARGET Qwt::Qwt)
  add_library(Qwt::Qwt UNKNOWN IMPORTED)
  set_target_properties(Qwt::Qwt PROPERTIES
    IMPORTED_LOCATION ${QWT_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${QWT_INCLUDE_DIR})
endif()
