gprmap_add_module(tiles
  SOURCES tiling.cpp tile_content.cpp tile_vdb.cpp vdb_layout.cpp store_manifest.cpp descriptor_file.cpp store_files.cpp tile_store.cpp
          octomap_export.cpp store_verify.cpp
  PUBLIC_DEPS gprmap::core
  PRIVATE_DEPS OpenVDB::openvdb octomap octomath)
