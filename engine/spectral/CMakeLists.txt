ambstudio_module(NAME spectral
  SOURCES
    fft.cpp
    window.cpp
    spectra.cpp
    fir_filter.cpp
    decimate.cpp
    streaming_decimator.cpp
    demodulate.cpp
  DEPENDS core stats
  LIBRARIES PUBLIC Eigen3::Eigen PRIVATE FFTW3::fftw3)
