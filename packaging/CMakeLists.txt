# Debian package of the GUI and the command line: `cpack -G DEB` in the build directory gives
# ambstudio_<version>_<arch>.deb. The binaries are installed by app/CMakeLists.txt; here the desktop entry,
# the icon, the bundled systems and the example data. The engine's libraries are static, so the binaries
# need only the Debian libraries dpkg-shlibdeps finds (Qt5, Qwt, OSMesa, SUNDIALS, matio, FFTW, TBB), and
# the install step drops the build tree's RUNPATH (CMAKE_INSTALL_RPATH is empty).
install(FILES ambstudio.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/ambstudio.svg DESTINATION share/icons/hicolor/scalable/apps)
# The bundled systems are compiled into the binaries (engine/amb/bundled_systems.cpp.in), so `--system sensed`
# works without these files; installed, they document every key and serve as the start of one's own system
# file ("base": "sensed" and changed keys, or a copy).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/systems ${PROJECT_SOURCE_DIR}/resources/examples
        DESTINATION share/ambstudio)

set(CPACK_PACKAGE_NAME ambstudio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "AMB Studio")
set(CPACK_PACKAGE_CONTACT "AMB Studio developers <ambstudio@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Robustness estimation of (self-sensing) active magnetic bearings")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "Nonlinear simulation of a 2-DOF 8-pole active magnetic bearing (sensed or DCM self-sensing), system "
    "identification of its nominal models, uncertainty and mu-analysis, as a Qt desktop tool (ambstudio) and "
    "a headless command line (ambstudio-cli).")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Runtime dependencies from the binaries' shared libraries (dpkg-shlibdeps, in dpkg-dev); fonts for the
# labels of figures and the window.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_GENERATOR DEB)
include(CPack)

# The package as a user gets it: built, unpacked into a temporary root, its ambstudio-cli run from there.
find_program(DPKG_DEB dpkg-deb)
add_test(NAME package_install
         COMMAND ${CMAKE_COMMAND} -DCPACK=${CMAKE_CPACK_COMMAND} -DDPKG_DEB=${DPKG_DEB}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_install
                 -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/package_install.cmake)
set_tests_properties(package_install PROPERTIES TIMEOUT 300)
