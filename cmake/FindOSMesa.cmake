# OSMesa (off-screen Mesa rendering).
include(AmbFindLibrary)
amb_find_library(OSMesa osmesa GL/osmesa.h OSMesa OSMesa::OSMesa)
