# Debian package of the GUI and the command line: `cpack -G DEB` in the build directory.
install(FILES ambstudio.desktop DESTINATION share/applications)
set(CPACK_PACKAGE_NAME ambstudio)
set(CPACK_PACKAGE_CONTACT "AMB Studio developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Robustness estimation of (self-sensing) active magnetic bearings")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
