set(CMAKE_AUTOMOC ON)
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Svg)
find_package(Qwt REQUIRED)
find_package(OSMesa REQUIRED)

add_library(ambwidgets
  bode_plot.cpp
  time_series_plot.cpp
  frequency_amplitude_plot.cpp
  monte_carlo_plot.cpp
  running_estimate_plot.cpp
  weight_plot.cpp
  diagnosis_plot.cpp
  mu_plot.cpp
  identification_plots.cpp
  discrepancy_plots.cpp
  figure_export.cpp
  offscreen_gl.cpp
  force_surface_view.cpp
  headless_application.cpp
  plot_style.cpp
  plot_interaction.cpp
  plot_view.cpp
  display_units.cpp
)
target_include_directories(ambwidgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Qt's signals/slots/emit macros would clash with engine names (ambstudio::signals): use Q_SIGNALS etc.
target_compile_definitions(ambwidgets PUBLIC QT_NO_KEYWORDS)
target_link_libraries(ambwidgets
  PUBLIC ambstudio::lti ambstudio::amb ambstudio::fagraph ambstudio::validate ambstudio::mu ambstudio::ident Qt5::Widgets Qt5::Svg Qwt::Qwt
  PRIVATE ambstudio::core ambstudio::io OSMesa::OSMesa)
# The widgets include only the engine modules linked above, never app/ (module_dependencies test).
ambstudio_check_includes(ambwidgets NAME widgets DIR widgets)
# Qwt 6.1's headers do not compile as C++20 (template-id destructors), so the Qt side is C++17;
# the engine's public headers stay C++17-clean for this reason.
set_target_properties(ambwidgets PROPERTIES CXX_STANDARD 17)
