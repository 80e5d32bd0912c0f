# libmatio (MATLAB .mat v5/v7.3 I/O).
include(AmbFindLibrary)
amb_find_library(Matio matio matio.h matio Matio::Matio)
