# The `gateway` benchmark (./egomi bench gateway): ensembling + publishing per tick,
# observation encoding, round trip against the replay server, 25 Hz tick jitter.
egomi_add_bench(NAME gateway SOURCES gateway_bench.cpp
  LIBS egomi_gateway egomi_test_support CLI11::CLI11 LOCK dev_shm)
add_dependencies(egomi_bench_gateway egomi_replay_server)
