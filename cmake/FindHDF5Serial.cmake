# Debian's serial HDF5 (the one behind libmatio's v7.3 files).
include(AmbFindLibrary)
amb_find_library(HDF5Serial hdf5-serial H5public.h hdf5_serial HDF5::Serial PATH_SUFFIXES hdf5/serial)
