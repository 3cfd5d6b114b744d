# ESP core: ask/tell, explicit seeds, no DDS, no Bullet.
add_library(ihu_esp STATIC esp.cpp)
add_library(ihu::esp ALIAS ihu_esp)
target_include_directories(ihu_esp PUBLIC ${PROJECT_SOURCE_DIR})
ihu_warnings(ihu_esp)
