gprmap_add_module(sim
  SOURCES gprmax_input.cpp waveform.cpp fdtd_model.cpp fdtd_solver.cpp simulation.cpp soil.cpp
          scene.cpp scene_random.cpp survey_line.cpp ground_truth.cpp survey.cpp
  PUBLIC_DEPS gprmap::core gprmap::io)
# The update kernels are the hot path: let the compiler vectorize them fully.
set_source_files_properties(fdtd_solver.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=fast")
