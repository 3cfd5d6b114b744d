# The MuJoCo bridge (issue 17): a second engine behind the same robot folder and Bridge, and
# the factory that picks a society's engine.
add_library(ihu_mujoco_bridge STATIC mujoco_world.cpp mujoco_bridge.cpp engine.cpp)
add_library(ihu::mujoco_bridge ALIAS ihu_mujoco_bridge)
target_link_libraries(ihu_mujoco_bridge PUBLIC ihu::physics_bridge ihu::physics ihu::society ihu_mujoco_engine)
ihu_warnings(ihu_mujoco_bridge)
