# Qwt for Qt5 (Debian's libqwt-qt5-dev ships no CMake config; its library lives outside the multiarch dir).
include(AmbFindLibrary)
amb_find_library(Qwt Qt5Qwt6 qwt_plot.h "qwt-qt5;qwt" Qwt::Qwt PATH_SUFFIXES qwt qwt-qt5 PATHS /usr/lib)
