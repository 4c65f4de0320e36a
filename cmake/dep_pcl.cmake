# PCL (Debian's libpcl-dev) for the completion module's primitive-fitting baseline and its
# nearest-neighbour searches. Only the components used are asked for; it must come after
# dep_openvdb, whose TBB CONFIG call keeps PCL's own TBB lookup from tripping over OpenVDB's.
find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree search sample_consensus segmentation)
# PCL's config exports include folders and definitions as variables, not targets: one interface
# target carries them for the modules that link PCL privately.
add_library(gprmap_pcl INTERFACE)
target_include_directories(gprmap_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
# The libraries of those components only (PCL_LIBRARIES would bring all of VTK as well).
target_link_libraries(gprmap_pcl INTERFACE ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
                      ${PCL_SEARCH_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES}
                      ${PCL_SEGMENTATION_LIBRARIES})
target_compile_definitions(gprmap_pcl INTERFACE ${PCL_DEFINITIONS})
