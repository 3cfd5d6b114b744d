# The bridge side of the tick protocol: what any bridge (physics or real robot) links.
add_library(ihu_bridge STATIC bridge_driver.cpp)
add_library(ihu::bridge ALIAS ihu_bridge)
target_link_libraries(ihu_bridge PUBLIC ihu::society ihu::tasks)
ihu_warnings(ihu_bridge)
