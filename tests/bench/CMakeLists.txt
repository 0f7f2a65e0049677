# Benchmarks (tests/bench).
