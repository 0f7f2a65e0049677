# The episode monitor's evaluation (deploy/episode): seq gaps, tracking errors, the
# demonstration's phase, checks against thresholds, and the report writers.
egomi_add_test(NAME episode_summary_test SOURCES episode_summary_test.cpp
  LIBS egomi_episode egomi_gateway_protocol LABEL unit)
