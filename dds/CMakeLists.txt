# The society over Fast DDS. The only folder that includes generated DDS types.
add_library(ihu_dds STATIC
  dds_fabric.cpp
  ros2_state.cpp
  serial_executor.cpp
  translate.cpp
)
add_library(ihu::dds ALIAS ihu_dds)
target_link_libraries(ihu_dds PUBLIC ihu::society PRIVATE ihu::dds_types ihu::ros2_types)
target_compile_definitions(ihu_dds PRIVATE IHU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ihu_warnings(ihu_dds)
