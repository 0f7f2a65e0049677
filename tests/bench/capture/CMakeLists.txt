# Benchmark `capture`: three VGA cameras at 30 fps and poses at 90 Hz into the raw episode
# recorder (x264 veryfast) against writing the same frames raw.
egomi_add_bench(NAME capture SOURCES capture_bench.cpp LIBS egomi_recorder CLI11::CLI11)
