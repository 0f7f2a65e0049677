# The `ik` benchmark: our solvers beside KDL's ChainIkSolverPos_NR_JL, same targets, same run.
egomi_add_bench(NAME ik SOURCES ik_bench.cpp LIBS egomi_ik egomi_ik_kdl_reference CLI11::CLI11)
