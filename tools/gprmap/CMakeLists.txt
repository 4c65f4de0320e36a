add_executable(gprmap main.cpp progress_bar.cpp cmd_simulate.cpp cmd_plot.cpp cmd_info.cpp
                      cmd_convert.cpp cmd_process.cpp cmd_scene.cpp cmd_dataset.cpp cmd_detect.cpp
                      cmd_train.cpp cmd_eval.cpp cmd_eval_map.cpp cmd_run.cpp cmd_store.cpp cmd_store_maintenance.cpp cmd_localize.cpp cmd_complete.cpp cli_helpers.cpp)
target_link_libraries(gprmap PRIVATE gprmap::pipeline gprmap::complete gprmap::localize gprmap::export gprmap::tiles gprmap::survey gprmap::detect gprmap::sim gprmap::proc gprmap::io gprmap::core CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      gprmap_warnings gprmap_arch)
# The binary is build/gprmap, as the README and the tests expect.
set_target_properties(gprmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
