# DESIGN.md: ident builds on lti, spectral (decimation), io and stats, and never reaches the simulator.
ambstudio_module(NAME ident
  SOURCES
    blas_kernels.cpp
    compressed_data.cpp
    identification_data.cpp
    innovations_model.cpp
    modal_form.cpp
    signal_scaling.cpp
    subspace.cpp
    arx.cpp
    pem.cpp
    validation.cpp
    identify.cpp
    data_diagnosis.cpp
    diagnostics.cpp
  DEPENDS core io lti spectral stats jobs
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE ${OPENBLAS_LIBRARY}
  NEVER amb)
