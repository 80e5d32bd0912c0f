# FFTW3, double precision.
include(AmbFindLibrary)
amb_find_library(FFTW3 fftw3 fftw3.h fftw3 FFTW3::fftw3)
