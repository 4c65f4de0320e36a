add_test(NAME cli_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:gprmap> ${GPRMAP_REFERENCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME cli_detect
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_detect.sh $<TARGET_FILE:gprmap> ${GPRMAP_REFERENCE_DIR})
set_tests_properties(cli_detect PROPERTIES TIMEOUT 300)
add_test(NAME cli_map
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_map.sh $<TARGET_FILE:gprmap> ${PROJECT_SOURCE_DIR} ${GPRMAP_REFERENCE_DIR})
set_tests_properties(cli_map PROPERTIES TIMEOUT 300)
add_test(NAME cli_complete
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_complete.sh $<TARGET_FILE:gprmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_complete PROPERTIES TIMEOUT 300)
add_test(NAME tools_ablation_seeds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ablation_seeds.sh ${PROJECT_SOURCE_DIR})
add_test(NAME cli_reference
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_reference.sh $<TARGET_FILE:gprmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_reference PROPERTIES TIMEOUT 120)
