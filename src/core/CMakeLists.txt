configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
gprmap_add_module(core
  SOURCES atomic_file.cpp logging.cpp progress.cpp radargram.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  PUBLIC_DEPS Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE_DEPS spdlog::spdlog)
