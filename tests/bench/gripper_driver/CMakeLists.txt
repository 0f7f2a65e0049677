# Benchmark `gripper`: command-to-status round trip and poll rate of the driver on the
# simulated 2F-85 over a pty, next to the 115200-baud bus minimum for the same frames.
egomi_add_bench(NAME gripper SOURCES gripper_bench.cpp LIBS egomi_gripper CLI11::CLI11)
