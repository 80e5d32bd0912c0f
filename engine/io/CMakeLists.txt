# lti: model files hold StateSpace models.
ambstudio_module(NAME io
  SOURCES
    atomic_file.cpp
    time_series.cpp
    csv.cpp
    csv_stream.cpp
    mat_file.cpp
    model_file.cpp
    json_text.cpp
  DEPENDS core lti
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Matio::Matio)
