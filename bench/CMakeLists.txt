# Benchmarks: programs that measure, never asserted in tests (docs/performance.md).
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE ihu::composer ihu::scripted_motion CLI11::CLI11)
set_target_properties(physics_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(physics_bench)

# Pole balancing, the ESP benchmark (bench/pole_bench.cpp; tests/pole_test.cpp).
add_library(ihu_pole STATIC pole/cart_pole.cpp pole/pole_task.cpp)
target_link_libraries(ihu_pole PUBLIC ihu::society)
ihu_warnings(ihu_pole)
add_executable(pole_bench pole_bench.cpp)
target_link_libraries(pole_bench PRIVATE ihu_pole ihu::optimizer CLI11::CLI11)
set_target_properties(pole_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(pole_bench)

# Scripted motions of the Aibo (stand-up, crawls): the model's physics checks.
add_library(ihu_scripted_motion STATIC scripted_motion.cpp)
add_library(ihu::scripted_motion ALIAS ihu_scripted_motion)
target_link_libraries(ihu_scripted_motion PUBLIC ihu::physics ihu::tasks)
ihu_warnings(ihu_scripted_motion)

# A scripted crawl under the walk's gait rules: what the Aibo model allows (docs/walk.md).
add_executable(crawl_bench crawl_bench.cpp)
target_link_libraries(crawl_bench PRIVATE ihu::scripted_motion CLI11::CLI11)
set_target_properties(crawl_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(crawl_bench)

add_executable(burst_bench burst_bench.cpp)
target_link_libraries(burst_bench PRIVATE ihu::composer CLI11::CLI11)
set_target_properties(burst_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(burst_bench)

# The physics settings' convergence study and throughput (docs/performance.md).
add_executable(physics_study physics_study.cpp)
target_link_libraries(physics_study PRIVATE ihu::scripted_motion ihu::composer CLI11::CLI11)
set_target_properties(physics_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(physics_study)

# Behaviour cloning of the society to the scripted stand-up (docs/stand_up.md).
add_executable(clone_society clone_society.cpp)
target_link_libraries(clone_society PRIVATE ihu::scripted_motion ihu::composer Eigen3::Eigen CLI11::CLI11)
set_target_properties(clone_society PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(clone_society)

# What a standing society needs: the stand-up's regulator as a script and as networks.
add_executable(regulator_probe regulator_probe.cpp)
target_link_libraries(regulator_probe PRIVATE ihu::composer CLI11::CLI11)
set_target_properties(regulator_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(regulator_probe)
