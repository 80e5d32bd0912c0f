# amb: the simulator the sweeps run on (and its system parameters); jobs: the thread pool, progress and
# cancellation; signals: the Excitation type of the sweep; spectral: the FFT of an excitation being
# evaluated; io: traces as TimeSeries. nlohmann_json (through amb): the graph file.
ambstudio_module(NAME fagraph
  SOURCES region_detection.cpp sweep_schedule.cpp consistency.cpp frequency_amplitude_graph.cpp graph_json.cpp
    excitation_evaluation.cpp excitation_design.cpp two_tone_test.cpp
  DEPENDS core io jobs signals spectral amb
  LIBRARIES PUBLIC Eigen3::Eigen)
