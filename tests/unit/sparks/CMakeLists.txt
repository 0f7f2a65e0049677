# sparks_svc unit tests: each score term and threshold, FIFO order and eviction, a still
# head, skipped NaN poses, offline == online (selector and the service's online memory),
# no allocation per step, frame downscaling, configuration, and the evaluation's ground truth.
egomi_add_test(NAME sparks_selector_test SOURCES selector_test.cpp LIBS egomi_sparks LABEL unit)
egomi_add_test(NAME sparks_online_test SOURCES online_test.cpp LIBS egomi_sparks_online LABEL unit)
egomi_add_test(NAME sparks_eval_test SOURCES eval_test.cpp LIBS egomi_sparks_eval LABEL unit)
