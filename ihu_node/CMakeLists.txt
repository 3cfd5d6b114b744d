add_library(ihu_ihu_node STATIC ihu_app.cpp)
add_library(ihu::ihu_node ALIAS ihu_ihu_node)
target_link_libraries(ihu_ihu_node PUBLIC ihu::society)
ihu_warnings(ihu_ihu_node)

add_executable(ihu_node main.cpp)
target_link_libraries(ihu_node PRIVATE ihu::ihu_node ihu::dds CLI11::CLI11)
set_target_properties(ihu_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(ihu_node)
