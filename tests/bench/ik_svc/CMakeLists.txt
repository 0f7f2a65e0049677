# The `ik` benchmark: our solvers beside KDL's ChainIkSolverPos_NR_JL, same targets, same run;
# then the head-envelope rows (the head solver on human head motions, new design beside old),
# which read the neck driver's rate limits from deploy/config/neck_driver.yaml in the source tree.
egomi_add_bench(NAME ik SOURCES ik_bench.cpp head_envelope_bench.cpp head_trajectory.cpp
  LIBS egomi_ik egomi_ik_kdl_reference egomi_motors egomi_config CLI11::CLI11)
target_compile_definitions(egomi_bench_ik PRIVATE EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
