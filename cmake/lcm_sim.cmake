# lcm_sim: the ODE simulator without ROS, speaking the LCM types of lcm/ (DESIGN.md §2).
# Included from CMakeLists.txt after catkin_package(). The core libraries stay free of LCM: only
# edwa_lcm_bridge, lcm_sim and their test see it.

pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen)
if(NOT LCM_GEN_EXECUTABLE)
  message(FATAL_ERROR "lcm-gen not found: install liblcm-bin (deps/debian-packages.txt)")
endif()

# C++ headers of the edwa_lcm types, generated at build time into the build tree (never into the
# sources): ${EDWA_LCM_GEN_DIR}/edwa_lcm/<type>.hpp. Re-run when a .lcm file changes.
set(EDWA_LCM_TYPES
  box_load_t
  energy_breakdown_t
  laser_scan_t
  load_changed_t
  load_set_t
  power_t
  sgv_state_t
  velocity_command_t
  wheel_torques_t
)
set(EDWA_LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcm_gen)
set(_edwa_lcm_sources)
set(_edwa_lcm_headers)
foreach(_type IN LISTS EDWA_LCM_TYPES)
  list(APPEND _edwa_lcm_sources ${PROJECT_SOURCE_DIR}/lcm/${_type}.lcm)
  list(APPEND _edwa_lcm_headers ${EDWA_LCM_GEN_DIR}/edwa_lcm/${_type}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${_edwa_lcm_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${EDWA_LCM_GEN_DIR}
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-std c++11 --cpp-hpath ${EDWA_LCM_GEN_DIR} ${_edwa_lcm_sources}
  DEPENDS ${_edwa_lcm_sources}
  COMMENT "lcm-gen: C++ headers of the edwa_lcm types"
  VERBATIM
)
add_custom_target(edwa_lcm_gen DEPENDS ${_edwa_lcm_headers})

# The bridge between an SgvSimulator and an lcm::LCM (library, so the test links the same code).
add_library(edwa_lcm_bridge
  src/lcm/lcm_sim_bridge.cpp
  ${_edwa_lcm_headers}
)
add_dependencies(edwa_lcm_bridge edwa_lcm_gen)
target_include_directories(edwa_lcm_bridge PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
# SYSTEM: lcm-gen's code is not ours to warn about.
target_include_directories(edwa_lcm_bridge SYSTEM PUBLIC $<BUILD_INTERFACE:${EDWA_LCM_GEN_DIR}>)
target_link_libraries(edwa_lcm_bridge PUBLIC edwa_sim PkgConfig::LCM)
set_target_properties(edwa_lcm_bridge PROPERTIES POSITION_INDEPENDENT_CODE ON)

# rosrun energy_dwa_local_planner lcm_sim (devel space: devel/lib/energy_dwa_local_planner/).
add_executable(lcm_sim src/nodes/lcm_sim.cpp)
target_link_libraries(lcm_sim edwa_lcm_bridge)
set_target_properties(lcm_sim PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# memq:// (in-process LCM), no network and no ROS master.
edwa_core_gtest(test_lcm_sim_bridge test/lcm/test_lcm_sim_bridge.cpp)
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_lcm_sim_bridge edwa_lcm_bridge)
  target_compile_definitions(test_lcm_sim_bridge PRIVATE
    EDWA_LCM_GEN_DIR="${EDWA_LCM_GEN_DIR}" EDWA_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
