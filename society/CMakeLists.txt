# Plain messages, robot description, networks, the IHU tick logic, the transport interface
# and the in-process bus. No DDS, no Bullet.
add_library(ihu_society STATIC
  ihu_unit.cpp
  inprocess_bus.cpp
  messages.cpp
  network.cpp
  robot_description.cpp
  shutdown_signal.cpp
  text_proto.cpp
)
add_library(ihu::society ALIAS ihu_society)
target_include_directories(ihu_society PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ihu_society PRIVATE IHU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ihu_society PUBLIC ihu::schema ${urdfdom_LIBRARIES})
target_include_directories(ihu_society SYSTEM PUBLIC ${urdfdom_INCLUDE_DIRS})
ihu_warnings(ihu_society)
