cmake_minimum_required(VERSION 3.25)
project(ihu_society VERSION 0.1.0 LANGUAGES CXX)

# Layers, each depending only on those above it:
#   idl/          wire and file schemas (generated C++)
#   evolver_node/esp   ESP core: no DDS, no Bullet, no robot words
#   society/      plain messages, robot description, networks, tick protocol, in-process bus
#   tasks/        fitness functions from bridge measurements (no Bullet)
#   dds/          Fast DDS transport: the only place generated DDS types are touched
#   physics_node/ Bullet bridge;  servo_bridge/  DYNAMIXEL servo-bus bridge and emulator
#   ihu_node/  one IHU;  evolver_node/  ESP driver + composer
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IhuHelpers)

# --version of every binary: the project's version and the commit it was configured from
execute_process(COMMAND git -C ${CMAKE_CURRENT_SOURCE_DIR} rev-parse --short HEAD
                OUTPUT_VARIABLE IHU_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT IHU_GIT_COMMIT)
  set(IHU_GIT_COMMIT "no git")
endif()
file(WRITE ${PROJECT_BINARY_DIR}/generated/ihu_version.h
     "#pragma once\n#define IHU_VERSION \"${PROJECT_VERSION} (${IHU_GIT_COMMIT})\"\n")
include_directories(${PROJECT_BINARY_DIR}/generated)

find_package(PkgConfig REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Protobuf REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)
# MuJoCo (libmujoco-dev 2.2.2), the second engine: Debian's mujoco::mujoco target names an
# include directory the package does not ship (/usr/include/libqhull_r), which CMake refuses,
# so the library and its header are found directly
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(ihu_mujoco_engine INTERFACE)
target_link_libraries(ihu_mujoco_engine INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(ihu_mujoco_engine SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Fuzzing and sanitizers (bench/fuzz.sh: clang): every target instrumented for libFuzzer, with
# AddressSanitizer and UndefinedBehaviorSanitizer; fuzz/ then builds one libFuzzer program per
# fuzz target.
option(IHU_FUZZ "build fuzz/'s libFuzzer programs, everything under ASan and UBSan (clang)" OFF)
if(IHU_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sanitizer builds (bench/sanitizers.sh): e.g. -DIHU_SANITIZE=address,undefined or thread.
set(IHU_SANITIZE "" CACHE STRING "build everything with -fsanitize=THIS (address,undefined; thread)")
if(IHU_SANITIZE)
  add_compile_options(-fsanitize=${IHU_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${IHU_SANITIZE})
endif()

include(CTest)

add_subdirectory(idl)
add_subdirectory(evolver_node/esp)
add_subdirectory(evolver_node/optimizer)
add_subdirectory(society)
add_subdirectory(tasks)
add_subdirectory(bridge)
add_subdirectory(dds)
add_subdirectory(physics_node)
add_subdirectory(mujoco_bridge)
add_subdirectory(servo_bridge)
add_subdirectory(ihu_node)
add_subdirectory(evolver_node)
add_subdirectory(bench)
add_subdirectory(viewer)
add_subdirectory(fuzz)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
