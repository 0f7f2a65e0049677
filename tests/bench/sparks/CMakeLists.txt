# The `sparks` benchmark: per-step cost of the SPARKS selection at L = 50, 100, 200 (K = 4)
# and its memory, next to copying one head frame, measured in the same run.
egomi_add_bench(NAME sparks SOURCES sparks_bench.cpp LIBS egomi_sparks_online CLI11::CLI11)
