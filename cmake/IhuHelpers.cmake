# Warnings applied per target, never globally.
function(ihu_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
endfunction()

# One line per test: ihu_add_test(name SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l] [SERIAL])
# SERIAL: ctest runs it alone (a test that measures wall-clock timing, or counts shared files).
function(ihu_add_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  ihu_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(IHU_SANITIZE)  # a sanitizer's build runs several times slower (bench/sanitizers.sh)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 6")
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${T_SERIAL}
               ENVIRONMENT "IHU_BIN_DIR=${PROJECT_BINARY_DIR}/bin;IHU_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
               LABELS "unit;${T_LABELS}"
    DISCOVERY_TIMEOUT 30)
endfunction()
