# Benchmark `can`: motor chain loop rate against the bus budget, driver CPU per cycle and
# command-to-frame latency on the simulated DM motors (userspace bus, simulated bit timing).
egomi_add_bench(NAME can SOURCES can_bench.cpp LIBS egomi_motors egomi_dm_sim CLI11::CLI11)
