# The engine-only build (the sanitizer job, AMBSTUDIO_ENGINE_ONLY) has the command line without Qt: every
# command but `figure`, so that the CLI contract tests run under ASan/UBSan too.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# `--version` and the window title.
add_compile_definitions(AMBSTUDIO_VERSION="${PROJECT_VERSION}")

# What the command line and the GUI share, no Qt: the LTI read-out (`ambstudio-cli lti`, the model properties)
# and the discrepancy task (`ambstudio-cli discrepancy`, the Residual → effect dock).
add_library(ambstudio_reports common/lti_report.cpp common/discrepancy_task.cpp)
target_include_directories(ambstudio_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ambstudio_reports PUBLIC ambstudio::lti ambstudio::discrepancy ambstudio::ident ambstudio::io ambstudio::jobs
                      ambstudio::amb ambstudio::pipeline
                      nlohmann_json::nlohmann_json PRIVATE ambstudio::core)

# Command-line commands, as a library so that tests can run them in-process too.
add_library(ambstudio_cli_commands
  cli/cli_app.cpp
  cli/mu_command.cpp
  cli/simulate_command.cpp
  cli/lti_command.cpp
  cli/fagraph_command.cpp
  cli/identify_command.cpp
  cli/identify_amb_command.cpp
  cli/diagnose_command.cpp
  cli/discrepancy_command.cpp
  cli/weights_command.cpp
  cli/montecarlo_command.cpp
)
target_include_directories(ambstudio_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ambstudio_cli_commands
  PUBLIC nlohmann_json::nlohmann_json ambstudio::jobs
  PRIVATE ambstudio_reports ambstudio::amb ambstudio::fagraph ambstudio::core ambstudio::discrepancy ambstudio::ident ambstudio::io ambstudio::lti ambstudio::mu
          ambstudio::pipeline ambstudio::signals ambstudio::uncertainty ambstudio::validate CLI11::CLI11)
add_executable(ambstudio-cli cli/cli_main.cpp)
target_link_libraries(ambstudio-cli PRIVATE ambstudio_cli_commands)
set_target_properties(ambstudio_reports ambstudio_cli_commands ambstudio-cli PROPERTIES CXX_STANDARD 17)

if(AMBSTUDIO_ENGINE_ONLY)
  target_compile_definitions(ambstudio_cli_commands PRIVATE AMBSTUDIO_NO_FIGURES)
  return()
endif()

set(CMAKE_AUTOMOC ON)
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
# Report pages with figures rendered headless through the widgets (the discrepancy report's HTML), shared by
# `figure`, `discrepancy --report` and the GUI.
add_library(ambstudio_report_pages common/discrepancy_page.cpp)
target_include_directories(ambstudio_report_pages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ambstudio_report_pages PUBLIC ambwidgets nlohmann_json::nlohmann_json
                      PRIVATE ambstudio::core ambstudio::discrepancy Qt5::Widgets)
set_target_properties(ambstudio_report_pages PROPERTIES CXX_STANDARD 17)
target_sources(ambstudio_cli_commands PRIVATE cli/figure_command.cpp)
target_link_libraries(ambstudio_cli_commands PRIVATE ambwidgets ambstudio_report_pages)
target_link_libraries(ambstudio-cli PRIVATE Qt5::Widgets)

# GUI pieces shared by the executable and the GUI tests.
add_library(ambstudio_gui
  gui/main_window.cpp
  gui/main_window_actions.cpp
  gui/workspace.cpp
  gui/project_model.cpp
  gui/project_file.cpp
  gui/result_views.cpp
  gui/live_trace.cpp
  gui/system_editor.cpp
  gui/job_runner.cpp
  gui/jobs_panel.cpp
  gui/simulation_dialog.cpp
  gui/data_import_dialog.cpp
  gui/fagraph_panel.cpp
  gui/identify_panel.cpp
  gui/model_properties.cpp
  gui/analysis_tasks.cpp
  gui/analysis_views.cpp
  gui/main_window_analysis.cpp
  gui/mu_panel.cpp
  gui/weights_panel.cpp
  gui/montecarlo_panel.cpp
  gui/identify_amb_panel.cpp
  gui/data_choice.cpp
  gui/diagnosis_panel.cpp
  gui/discrepancy_panel.cpp
)
target_include_directories(ambstudio_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ambstudio_gui
  PUBLIC ambwidgets ambstudio::amb ambstudio::fagraph ambstudio::ident ambstudio::jobs ambstudio::mu ambstudio::pipeline
         ambstudio::uncertainty ambstudio::validate ambstudio::discrepancy ambstudio_reports ambstudio_report_pages Qt5::Widgets
  PRIVATE ambstudio::core ambstudio::io ambstudio::signals ambstudio::spectral)

add_executable(ambstudio gui/gui_main.cpp)
target_link_libraries(ambstudio PRIVATE ambstudio_gui)

# C++17 like widgets/ (Qwt 6.1 headers).
set_target_properties(ambstudio_gui ambstudio PROPERTIES CXX_STANDARD 17)

install(TARGETS ambstudio ambstudio-cli RUNTIME DESTINATION bin)
