# Benchmark `convert`: three 640x480 cameras at 30 fps of a raw episode into LeRobot v2.1
# dataset videos (remux, x264 veryfast, SVT-AV1 preset 12) against the bare encoder.
egomi_add_bench(NAME convert SOURCES convert_bench.cpp LIBS egomi_lerobot_video egomi_recorder CLI11::CLI11)
