# Learning (DESIGN.md §6): MLP inference in the core, the dataset generator and benchmark tools,
# their tests. Included from the end of CMakeLists.txt.

# MLP model files and batched inference belong to the core: the planner's energy critic uses them.
target_sources(edwa_core PRIVATE
  src/common/sha256.cpp
  src/learning/feature_catalog.cpp
  src/learning/mlp_evaluator.cpp
  src/learning/mlp_model.cpp
)

# Tests (gtest, no ROS master).
edwa_core_gtest(test_mlp_model test/learning/test_mlp_model.cpp)
edwa_core_gtest(test_mlp_evaluator test/learning/test_mlp_evaluator.cpp)
edwa_core_gtest(test_mlp_no_alloc test/learning/test_mlp_no_alloc.cpp)
