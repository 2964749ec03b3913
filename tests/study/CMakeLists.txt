# tests/study: the simulated study (tools/study) and the replay of real recordings (tools/replay).
pks_add_test(NAME test_study_scenario SOURCES test_study_scenario.cpp LIBS pks_study TIMEOUT 120)
target_compile_definitions(test_study_scenario PRIVATE PKS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
pks_add_test(NAME test_study_metrics SOURCES test_study_metrics.cpp LIBS pks_study TIMEOUT 120)
pks_add_test(NAME test_study_operator SOURCES test_study_operator.cpp LIBS pks_study TIMEOUT 300)
pks_add_test(NAME test_study_determinism SOURCES test_study_determinism.cpp LIBS pks_study TIMEOUT 600)
pks_add_test(NAME test_study_ik SOURCES test_study_ik.cpp LIBS pks_study TIMEOUT 300)
pks_add_test(NAME test_study_replay SOURCES test_study_replay.cpp LIBS pks_replay TIMEOUT 600)
