# Bullet bridge library (robot model + world) and the physics_node executable.
add_library(ihu_physics STATIC
  robot_model.cpp
  world.cpp
)
add_library(ihu::physics ALIAS ihu_physics)
target_link_libraries(ihu_physics PUBLIC ihu::society PkgConfig::BULLET)
ihu_warnings(ihu_physics)

# --- the physics bridge and the executable (added by the integrator) ---
add_library(ihu_physics_bridge STATIC physics_bridge.cpp)
add_library(ihu::physics_bridge ALIAS ihu_physics_bridge)
target_link_libraries(ihu_physics_bridge PUBLIC ihu::physics ihu::society)
ihu_warnings(ihu_physics_bridge)

add_executable(physics_node main.cpp)
target_link_libraries(physics_node PRIVATE ihu::mujoco_bridge ihu::bridge_node CLI11::CLI11)
set_target_properties(physics_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(physics_node)
