# libmatio (MATLAB .mat v5/v7.3 I/O), with the serial HDF5 behind its v7.3 files (io quiets HDF5's error
# printing and its exit-time cleanup, engine/io/mat_file.cpp).
include(AmbFindLibrary)
amb_find_library(Matio matio matio.h matio Matio::Matio)
find_package(HDF5Serial REQUIRED)
if(TARGET Matio::Matio)
  get_target_property(matio_links Matio::Matio INTERFACE_LINK_LIBRARIES)
  if(NOT "HDF5::Serial" IN_LIST matio_links)
    set_property(TARGET Matio::Matio APPEND PROPERTY INTERFACE_LINK_LIBRARIES HDF5::Serial)
  endif()
endif()
