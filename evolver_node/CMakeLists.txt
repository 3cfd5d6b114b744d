# The evolver: experiment configs, champions, the farm, the evolution loop (no Bullet).
add_library(ihu_evolver STATIC
  champion.cpp
  checkpoint.cpp
  evolution.cpp
  experiment.cpp
  farm.cpp
  gait.cpp
  progress.cpp
  svg_plot.cpp
)
add_library(ihu::evolver ALIAS ihu_evolver)
target_link_libraries(ihu_evolver PUBLIC ihu::optimizer ihu::society ihu::tasks)
ihu_warnings(ihu_evolver)

# The in-process composition: the one place the evolver side meets Bullet.
add_library(ihu_composer STATIC composer.cpp mcap_writer.cpp recording.cpp)
add_library(ihu::composer ALIAS ihu_composer)
target_link_libraries(ihu_composer PUBLIC ihu::evolver ihu::bridge ihu::physics_bridge ihu::mujoco_bridge)
ihu_warnings(ihu_composer)

add_library(ihu_evolver_commands STATIC commands.cpp)
target_link_libraries(ihu_evolver_commands PUBLIC ihu::composer ihu::dds)
ihu_warnings(ihu_evolver_commands)

add_executable(evolver_node main.cpp)
target_link_libraries(evolver_node PRIVATE ihu_evolver_commands CLI11::CLI11)
set_target_properties(evolver_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(evolver_node)
