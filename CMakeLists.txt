cmake_minimum_required(VERSION 3.16)
project(energy_dwa_local_planner LANGUAGES C CXX)

# ROS 1's Python tools (catkin, genmsg, dynamic_reconfigure) must run on Debian's interpreter.
if(NOT PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for catkin's tools")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# Portable by default: binaries for the architecture's baseline (x86-64: SSE2) run on any CPU of
# it. The MLP kernel is also compiled for AVX2 and AVX-512 and picks the widest this CPU has at
# run time (cmake/learning.cmake, src/learning/mlp_kernel.hpp). EDWA_NATIVE_ARCH=ON compiles
# everything (Eigen's batched rollouts and critics too) for the build machine's CPU instead
# (-march=native): faster there (README, "Portable builds"), and not runnable on an older one.
option(EDWA_NATIVE_ARCH "Optimise everything for the build machine's CPU (-march=native); off: portable" OFF)
if(EDWA_NATIVE_ARCH)
  add_compile_options(-march=native)
  # GCC 12 warns "'__Y' may be used uninitialized" inside its own avx512fintrin.h wherever Eigen's
  # AVX-512 code is inlined (about 500 times over the package): a known false positive of that
  # header, not about our code.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
message(STATUS "energy_dwa_local_planner: EDWA_NATIVE_ARCH=${EDWA_NATIVE_ARCH} (${CMAKE_SYSTEM_PROCESSOR})")

set(EDWA_ROS_COMPONENTS
  roscpp std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs rosgraph_msgs diagnostic_msgs
  visualization_msgs tf2 tf2_ros tf2_geometry_msgs actionlib actionlib_msgs move_base_msgs
  dynamic_reconfigure)
find_package(catkin REQUIRED COMPONENTS ${EDWA_ROS_COMPONENTS} message_generation)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_message_files(DIRECTORY msg FILES BoxLoad.msg EnergyBreakdown.msg LoadChanged.msg LoadEstimate.msg MissionSection.msg SgvPower.msg)
add_service_files(DIRECTORY srv FILES GetGroundTruth.srv SetLoads.srv SetSection.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
generate_dynamic_reconfigure_options(cfg/EnergyDWAPlanner.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES edwa_core edwa_map edwa_sim edwa_estimation edwa_planning edwa_mission
  CATKIN_DEPENDS ${EDWA_ROS_COMPONENTS} message_runtime
)

# edwa_core_gtest(name sources...): a gtest of the core, run without a ROS master.
function(edwa_core_gtest name)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${ARGN})
    target_link_libraries(${name} edwa_core GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# -----------------------------------------------------------------------------------------------
# Core: plain C++17 + Eigen, no ROS headers (DESIGN.md §2). Everything numerical lives here.
# -----------------------------------------------------------------------------------------------
add_library(edwa_core
  src/common/invalid_input.cpp
  src/common/job_runner.cpp
  src/common/json_writer.cpp
  src/common/noise_type.cpp
  src/common/text_file.cpp
  src/common/yaml_reader.cpp
  src/dynamics/box_load.cpp
  src/dynamics/drive_geometry.cpp
  src/dynamics/inertial_params.cpp
  src/dynamics/kinetic_model.cpp
  src/dynamics/load_composition.cpp
  src/dynamics/regressor.cpp
  src/dynamics/resistance.cpp
  src/dynamics/rk4_integrator.cpp
  src/dynamics/support_loads.cpp
  src/dynamics/vehicle_spec.cpp
  src/energy/battery.cpp
  src/energy/power_model.cpp
  src/energy/energy_breakdown.cpp
  src/sgv_config.cpp
)
target_include_directories(edwa_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_core PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_definitions(edwa_core PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(edwa_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Maps, scans and scenarios, below the simulator and the planner: map_server maps loaded with OpenCV,
# the worlds' scenario files (start, sections with their load sets, unexpected obstacles).
add_library(edwa_map src/map/occupancy_map.cpp src/map/scenario.cpp)
target_include_directories(edwa_map PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_map PUBLIC edwa_core PRIVATE opencv_core opencv_imgcodecs)
target_compile_definitions(edwa_map PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # worlds/ (scenarioPath)
set_target_properties(edwa_map PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Simulator: ODE rigid bodies, OctoMap lidar (still no ROS).
add_library(edwa_sim
  src/sim/lidar.cpp
  src/sim/pure_pursuit.cpp
  src/sim/ode_contacts.cpp
  src/sim/sgv_simulator.cpp
  src/sim/sgv_vehicle.cpp
  src/sim/sim_params.cpp
  src/sim/velocity_controller.cpp
)
target_include_directories(edwa_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(edwa_sim SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(edwa_sim PUBLIC edwa_core edwa_map PRIVATE PkgConfig::ODE ${OCTOMAP_LIBRARIES})
target_compile_definitions(edwa_sim PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(edwa_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Estimation: the load identifier (least squares), the paper's MLP estimator and the windowed one.
add_library(edwa_estimation
  src/estimation/estimation_session.cpp
  src/estimation/least_squares_estimator.cpp
  src/estimation/load_trust.cpp
  src/estimation/mlp_load_estimator.cpp
  src/estimation/mlp_window_estimator.cpp
  src/estimation/motion_window.cpp
  src/estimation/savitzky_golay.cpp
)
target_include_directories(edwa_estimation PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_estimation PUBLIC edwa_core)
set_target_properties(edwa_estimation PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Planning: the energy-aware DWA core (rollouts, critics, costmap views).
add_library(edwa_planning
  src/planning/critic_registry.cpp
  src/planning/cycle_profile.cpp
  src/planning/dwa_planner.cpp
  src/planning/energy_critic.cpp
  src/planning/footprint.cpp
  src/planning/grid_distance.cpp
  src/planning/local_grid.cpp
  src/planning/mlp_torque_predictor.cpp
  src/planning/obstacle_critic.cpp
  src/planning/obstacle_field.cpp
  src/planning/grid_distance_critic.cpp
  src/planning/oscillation_critic.cpp
  src/planning/planner_params.cpp
  src/planning/progress_monitor.cpp
  src/planning/torque_predictor.cpp
  src/planning/torque_predictor_factory.cpp
  src/planning/trajectory_generator.cpp
)
target_include_directories(edwa_planning PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(edwa_planning SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(edwa_planning PUBLIC edwa_core edwa_map opencv_core opencv_imgproc)
target_compile_definitions(edwa_planning PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(edwa_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Mission: the warehouse and lab missions on the simulator with the planner and estimator.
add_library(edwa_mission src/mission/mission_report.cpp src/mission/mission_runner.cpp
  src/mission/ranking_agreement.cpp src/mission/trajectory_replay.cpp)
target_include_directories(edwa_mission PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_mission PUBLIC edwa_planning edwa_estimation edwa_sim)
set_target_properties(edwa_mission PROPERTIES POSITION_INDEPENDENT_CODE ON)

# -----------------------------------------------------------------------------------------------
# Tools
# -----------------------------------------------------------------------------------------------
add_executable(fig4_demo src/tools/fig4_demo.cpp)
target_link_libraries(fig4_demo edwa_core)
add_executable(estimator_bench src/tools/estimator_bench.cpp)
target_link_libraries(estimator_bench edwa_sim edwa_estimation)
target_compile_definitions(estimator_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(mission_bench src/tools/mission_bench.cpp)
target_link_libraries(mission_bench edwa_mission)
target_compile_definitions(mission_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(planner_bench src/tools/planner_bench.cpp)
target_link_libraries(planner_bench edwa_mission)
target_compile_definitions(planner_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EDWA_NATIVE_ARCH_BUILD=$<BOOL:${EDWA_NATIVE_ARCH}>)
add_executable(trajectory_energy_bench src/tools/trajectory_energy_bench.cpp)
target_link_libraries(trajectory_energy_bench edwa_mission)
target_compile_definitions(trajectory_energy_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(sim_bench src/tools/sim_bench.cpp)
target_link_libraries(sim_bench edwa_sim)
target_compile_definitions(sim_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# -----------------------------------------------------------------------------------------------
# Tests of the core and simulator: gtest, no ROS master.
# -----------------------------------------------------------------------------------------------
edwa_core_gtest(test_load_composition test/dynamics/test_load_composition.cpp)
edwa_core_gtest(test_kinetic_model test/dynamics/test_kinetic_model.cpp)
edwa_core_gtest(test_regressor test/dynamics/test_regressor.cpp)
edwa_core_gtest(test_energy test/energy/test_energy.cpp)
edwa_core_gtest(test_sgv_config test/common/test_sgv_config.cpp)
edwa_core_gtest(test_occupancy_map test/sim/test_occupancy_map.cpp)
edwa_core_gtest(test_simulator test/sim/test_simulator.cpp)
edwa_core_gtest(test_lidar test/sim/test_lidar.cpp)
edwa_core_gtest(test_energy_breakdown test/sim/test_energy_breakdown.cpp)
edwa_core_gtest(test_worlds test/sim/test_worlds.cpp)
edwa_core_gtest(test_least_squares_estimator test/estimation/test_least_squares_estimator.cpp)
edwa_core_gtest(test_planner test/planning/test_planner.cpp)
edwa_core_gtest(test_trajectory_generator test/planning/test_trajectory_generator.cpp)
edwa_core_gtest(test_local_grid test/planning/test_local_grid.cpp)
edwa_core_gtest(test_critics test/planning/test_critics.cpp)
edwa_core_gtest(test_cycle_profile test/planning/test_cycle_profile.cpp)
edwa_core_gtest(test_dwa_parameters test/planning/test_dwa_parameters.cpp)
edwa_core_gtest(test_mission_runner test/mission/test_mission_runner.cpp)
edwa_core_gtest(test_mission_failures test/mission/test_mission_failures.cpp)
edwa_core_gtest(test_speed_limits test/mission/test_speed_limits.cpp)
edwa_core_gtest(test_trajectory_replay test/mission/test_trajectory_replay.cpp)
edwa_core_gtest(test_fuzz_files test/fuzz/test_fuzz_files.cpp)
edwa_core_gtest(test_job_runner test/common/test_job_runner.cpp)
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_sgv_config edwa_sim)  # (sim.yaml's integer fields)
  target_link_libraries(test_occupancy_map edwa_sim opencv_imgcodecs)
  target_include_directories(test_occupancy_map SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_simulator edwa_sim)
  target_link_libraries(test_lidar edwa_sim)
  target_link_libraries(test_energy_breakdown edwa_sim)
  target_link_libraries(test_worlds edwa_sim)
  target_link_libraries(test_least_squares_estimator edwa_estimation)
  target_link_libraries(test_planner edwa_planning edwa_sim)  # the obstacle world, the lidar
  target_link_libraries(test_trajectory_generator edwa_planning)
  target_link_libraries(test_local_grid edwa_planning)
  target_link_libraries(test_critics edwa_planning)
  target_link_libraries(test_cycle_profile edwa_planning)
  target_link_libraries(test_dwa_parameters edwa_planning)
  target_link_libraries(test_mission_runner edwa_mission)
  target_link_libraries(test_mission_failures edwa_mission)
  target_link_libraries(test_speed_limits edwa_mission)
  target_link_libraries(test_trajectory_replay edwa_mission)
  target_link_libraries(test_fuzz_files edwa_planning edwa_sim)
  # scripts/sweep.py (issue 12, item 4): a Python unittest on /usr/bin/python3, its JUnit XML
  # written by rosunit beside the gtests'; it runs the real mission_bench on the corridor.
  catkin_run_tests_target(pyunit test_sweep pyunit-test_sweep.xml
    # One shell command line (catkin's run_tests.py runs each COMMAND item as one).
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_sweep.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_sweep.xml"
    DEPENDENCIES mission_bench)
  # scripts/soak.py (issue 16, item 5): its pure parts (/proc parsing, the figures, the checks, the
  # report from a recorded run); no navigation or ROS master needed. `make soak` runs the soak itself.
  catkin_run_tests_target(pyunit test_soak pyunit-test_soak.xml
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_soak.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_soak.xml")
  # scripts/make_worlds.py (issue 14, item 6): it writes exactly the committed worlds/, refuses a
  # world that breaks a check, and its YAML values read back (numpy, PIL, PyYAML; no ROS master).
  catkin_run_tests_target(pyunit test_make_worlds pyunit-test_make_worlds.xml
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_make_worlds.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_make_worlds.xml")
  # The benchmarks' -j (issue 15, item 4): mission_bench and load_worth give the same JSON with
  # -j 1 and -j 2 (the corridor and two small load cases), run_table1.py's job runner.
  catkin_run_tests_target(pyunit test_parallel_tools pyunit-test_parallel_tools.xml
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_parallel_tools.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_parallel_tools.xml"
    DEPENDENCIES mission_bench load_worth)
  # Table 1's excitation (issue 17): which samples can show the CoM through eq. 6 (the C++ tool
  # dataset_excitation), model 1's RMSE on them (scripts/excitation.py, used by scripts/train.py).
  catkin_run_tests_target(pyunit test_excitation pyunit-test_excitation.xml
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_excitation.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_excitation.xml"
    DEPENDENCIES make_dataset dataset_excitation)
endif()

# -----------------------------------------------------------------------------------------------
# Further parts, one file each under cmake/ (keep one include line per part here).
# -----------------------------------------------------------------------------------------------
include(cmake/floor.cmake)
include(cmake/load_worth.cmake)
include(cmake/learning.cmake)
include(cmake/ros_nodes.cmake)
include(cmake/lcm_sim.cmake)
include(cmake/nav_core_plugin.cmake)
