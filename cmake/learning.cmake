# Learning (DESIGN.md §6): MLP inference in the core, the dataset generator and benchmark tools,
# their tests. Included from the end of CMakeLists.txt.

# MLP model files and batched inference belong to the core: the planner's energy critic uses them.
# The kernel is compiled for the build's target and, on x86-64, for AVX2 (x86-64-v3) and AVX-512
# (x86-64-v4) in their own files, listed last (src/learning/mlp_kernel.hpp): MlpEvaluator runs the
# widest the CPU has, so the portable build loses nothing there.
target_sources(edwa_core PRIVATE
  src/learning/feature_catalog.cpp
  src/learning/mlp_evaluator.cpp
  src/learning/mlp_model.cpp
  src/learning/mlp_kernel_generic.cpp
)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(edwa_core PRIVATE src/learning/mlp_kernel_avx2.cpp src/learning/mlp_kernel_avx512.cpp)
  set_source_files_properties(src/learning/mlp_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
  set_source_files_properties(src/learning/mlp_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v4")
endif()

# Dataset generation: load and profile sampling, the `model` and `sim` sources, noise, files.
# Datasets are named by their SHA-256, computed with OpenSSL's libcrypto (libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(edwa_learning
  src/common/sha256.cpp
  src/learning/dataset_builder.cpp
  src/learning/dataset_file.cpp
  src/learning/derivative_filter.cpp
  src/learning/episode_generator.cpp
  src/learning/load_sampler.cpp
  src/learning/model_source.cpp
  src/learning/reference_profile.cpp
  src/learning/sim_source.cpp
)
target_include_directories(edwa_learning PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_learning PUBLIC edwa_core edwa_sim PRIVATE OpenSSL::Crypto)
set_target_properties(edwa_learning PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(make_dataset src/tools/make_dataset.cpp)
target_link_libraries(make_dataset edwa_learning)
# Each sample's CoM sensitivity by eq. 6 (Table 1's exciting samples, scripts/excitation.py).
add_executable(dataset_excitation src/tools/dataset_excitation.cpp)
target_link_libraries(dataset_excitation edwa_learning)

# The windowed model 1's training data (mlp_window): the start manoeuvre on the ODE simulator.
add_executable(make_window_dataset src/tools/make_window_dataset.cpp)
target_link_libraries(make_window_dataset edwa_learning edwa_estimation)

add_executable(mlp_bench src/tools/mlp_bench.cpp)
target_link_libraries(mlp_bench edwa_core)
target_compile_definitions(mlp_bench PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Tests (gtest, no ROS master).
edwa_core_gtest(test_mlp_model test/learning/test_mlp_model.cpp)
edwa_core_gtest(test_mlp_evaluator test/learning/test_mlp_evaluator.cpp)
edwa_core_gtest(test_mlp_golden test/learning/test_mlp_golden.cpp)
edwa_core_gtest(test_mlp_no_alloc test/learning/test_mlp_no_alloc.cpp)
edwa_core_gtest(test_dataset test/learning/test_dataset.cpp)
edwa_core_gtest(test_learning_smoke test/learning/test_learning_smoke.cpp)
# Model 2 in the planner's energy critic, model 1 in the load estimator.
edwa_core_gtest(test_mlp_torque_predictor test/planning/test_mlp_torque_predictor.cpp)
edwa_core_gtest(test_mlp_load_estimator test/estimation/test_mlp_load_estimator.cpp)
edwa_core_gtest(test_mlp_window_estimator test/estimation/test_mlp_window_estimator.cpp)
if(CATKIN_ENABLE_TESTING)
  # The default models' dataset probe is regenerated with the real tool (make_dataset).
  add_dependencies(test_mlp_model make_dataset)
  target_link_libraries(test_mlp_model edwa_learning)  # readDataset, for the probe's columns
  target_compile_definitions(test_mlp_model PRIVATE
    EDWA_MAKE_DATASET="$<TARGET_FILE:make_dataset>"
    EDWA_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}/default_models_probe")
  # The shipped model's dataset probe is regenerated with the real tool (make_window_dataset).
  target_link_libraries(test_mlp_window_estimator edwa_estimation edwa_sim edwa_learning)
  add_dependencies(test_mlp_window_estimator make_window_dataset)
  target_compile_definitions(test_mlp_window_estimator PRIVATE
    EDWA_MAKE_WINDOW_DATASET="$<TARGET_FILE:make_window_dataset>"
    EDWA_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}/window_probe")
  target_link_libraries(test_mlp_torque_predictor edwa_planning)
  target_link_libraries(test_mlp_load_estimator edwa_estimation)
  target_link_libraries(test_dataset edwa_learning)
  # The smoke test runs the real tools: make_dataset, then scripts/train.py on /usr/bin/python3.
  target_link_libraries(test_learning_smoke edwa_learning)
  add_dependencies(test_learning_smoke make_dataset)
  target_compile_definitions(test_learning_smoke PRIVATE
    EDWA_MAKE_DATASET="$<TARGET_FILE:make_dataset>"
    EDWA_SMOKE_DIR="${CMAKE_CURRENT_BINARY_DIR}/learning_smoke")
endif()
