include(GoogleTest)
find_package(GTest REQUIRED)

include(${CMAKE_CURRENT_SOURCE_DIR}/physics_tests.cmake)

# Layer by layer: networks, quantisation, ESP, robot files.
ihu_add_test(network_test SOURCES network_test.cpp LIBS ihu::society)
ihu_add_test(quantisation_test SOURCES quantisation_test.cpp LIBS ihu::society)
ihu_add_test(esp_test SOURCES esp_test.cpp LIBS ihu::esp)
ihu_add_test(cmaes_test SOURCES cmaes_test.cpp LIBS ihu::optimizer TIMEOUT 300)
ihu_add_test(cmaes_per_network_test SOURCES cmaes_per_network_test.cpp LIBS ihu::optimizer)
ihu_add_test(cosyne_test SOURCES cosyne_test.cpp LIBS ihu::optimizer)
ihu_add_test(robot_description_test SOURCES robot_description_test.cpp LIBS ihu::society)

# Whole societies: in-process and real Fast DDS processes must agree bit for bit.
ihu_add_test(society_equivalence_test SOURCES society_equivalence_test.cpp LIBS ihu::evolver TIMEOUT 300)
ihu_add_test(bad_input_test SOURCES bad_input_test.cpp LIBS ihu::society)
ihu_add_test(protocol_test SOURCES protocol_test.cpp LIBS ihu::composer)
ihu_add_test(launcher_test SOURCES launcher_test.cpp LIBS ihu::society TIMEOUT 400)
ihu_add_test(farm_test SOURCES farm_test.cpp LIBS ihu::society TIMEOUT 400)
ihu_add_test(experiment_test SOURCES experiment_test.cpp LIBS ihu::evolver)
ihu_add_test(obstacle_avoidance_test SOURCES obstacle_avoidance_test.cpp LIBS ihu::tasks)
ihu_add_test(dds_profiles_test SOURCES dds_profiles_test.cpp LIBS ihu::dds fastrtps)
ihu_add_test(translate_test SOURCES translate_test.cpp LIBS ihu::dds ihu::dds_types)
ihu_add_test(serial_executor_test SOURCES serial_executor_test.cpp LIBS ihu::dds)
ihu_add_test(champion_test SOURCES champion_test.cpp LIBS ihu::composer)
ihu_add_test(in_process_workers_test SOURCES in_process_workers_test.cpp LIBS ihu::composer)
ihu_add_test(clone_test SOURCES clone_test.cpp LIBS ihu::society TIMEOUT 300)
ihu_add_test(regulator_probe_test SOURCES regulator_probe_test.cpp LIBS ihu::society)
ihu_add_test(posture_test SOURCES posture_test.cpp LIBS ihu::tasks)
ihu_add_test(walk_rules_test SOURCES walk_rules_test.cpp LIBS ihu::tasks)
ihu_add_test(gait_test SOURCES gait_test.cpp LIBS ihu::evolver)
ihu_add_test(workers_test SOURCES workers_test.cpp LIBS ihu::society)
# SERIAL: TermOfADdsEvolverLeavesNoSharedMemoryFilesBehind counts the files /dev/shm gains, which
# another DDS test running beside it would add to
ihu_add_test(checkpoint_test SOURCES checkpoint_test.cpp LIBS ihu::society TIMEOUT 300 SERIAL)
ihu_add_test(pole_test SOURCES pole_test.cpp LIBS ihu_pole TIMEOUT 300)

# The servo bus: DYNAMIXEL Protocol 2.0 packets and the emulated bus on a pseudo-terminal.
ihu_add_test(dynamixel_test SOURCES dynamixel_test.cpp LIBS ihu::servo_bus)
ihu_add_test(servo_emulator_test SOURCES servo_emulator_test.cpp LIBS ihu::servo_bus)
ihu_add_test(servo_bridge_test SOURCES servo_bridge_test.cpp LIBS ihu::servo_bridge TIMEOUT 300)
# Real-time bridges: a 33-process Aibo society paced by the wall clock.
ihu_add_test(real_time_test SOURCES real_time_test.cpp LIBS ihu::society TIMEOUT 300 SERIAL)
ihu_add_test(emergency_stop_test SOURCES emergency_stop_test.cpp LIBS ihu::society TIMEOUT 300)

# One evolution on 2 in-process workers, 1 and 2 local societies, and societies on network-
# namespace "hosts" (multicast, then a discovery server): one champion (root; ip netns).
add_test(NAME HostsTest.WorkersLocalSocietiesAndNamespaceHostsGiveOneChampion
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hosts_test.sh)
set_tests_properties(HostsTest.WorkersLocalSocietiesAndNamespaceHostsGiveOneChampion PROPERTIES
                     TIMEOUT 400 ENVIRONMENT "IHU_BIN_DIR=${PROJECT_BINARY_DIR}/bin;IHU_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
ihu_add_test(mujoco_test SOURCES mujoco_test.cpp LIBS ihu::mujoco_bridge ihu::scripted_motion ihu::composer)
# Recordings: MCAP read back by @mcap/core (viewer/, npm), in-process and over 33 DDS processes.
ihu_add_test(recording_test SOURCES recording_test.cpp LIBS ihu::society TIMEOUT 300)
# The replay viewer in headless Chromium (Debian's chromium; bootstrap.sh installs it).
ihu_add_test(viewer_test SOURCES viewer_test.cpp LIBS ihu::society TIMEOUT 600)
# ROS 2 naming: a plain Fast DDS subscriber with ROS 2's names hears a society (physics_node --ros2).
ihu_add_test(ros2_naming_test SOURCES ros2_naming_test.cpp LIBS ihu::society ihu::ros2_types TIMEOUT 300)
# DDS-Security: a secure society's champion, and strangers refused (launch_scripts/secure_society.sh, openssl).
ihu_add_test(security_test SOURCES security_test.cpp LIBS ihu::society ihu::dds ihu::dds_types fastrtps TIMEOUT 400)
# Fuzz targets, replayed: each one's seed corpus (fuzz/corpus/) and a fixed set of mutations.
foreach(target robot experiment champion checkpoint dds society)
  set(mutations 10000)
  if(target STREQUAL "dds")
    set(mutations 200000)
  elseif(target STREQUAL "society")
    set(mutations 5000)
  endif()
  add_test(NAME FuzzTest.${target}
           COMMAND ${PROJECT_BINARY_DIR}/bin/fuzz_replay --target ${target}
                   --corpus ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target} --mutations ${mutations} --seed 1)
  set_tests_properties(FuzzTest.${target} PROPERTIES TIMEOUT 300)
endforeach()
