configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
file(GLOB GPRMAP_SCHEMA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.json)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${GPRMAP_SCHEMA_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding schemas/*.json")
gprmap_add_module(core
  SOURCES atomic_file.cpp replaceable_file.cpp input_file.cpp staged_folder.cpp temporary_folder.cpp interrupt.cpp classes.cpp file_checksum.cpp crs.cpp geodesy.cpp json_schema.cpp logging.cpp parallel.cpp progress.cpp random.cpp
          text.cpp csv_table.cpp
          radargram.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/version.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp
  PUBLIC_DEPS Eigen3::Eigen fmt::fmt Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE_DEPS spdlog::spdlog GeographicLib::GeographicLib ZLIB::ZLIB)
target_include_directories(gprmap_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
