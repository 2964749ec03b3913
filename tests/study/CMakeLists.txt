# SPDX-License-Identifier: MIT
# tests/study: the simulated study (tools/study) and the replay of real recordings (tools/replay).
pks_add_test(NAME test_study_scenario SOURCES test_study_scenario.cpp LIBS pks_study pks_config_table
             TIMEOUT 120)
target_compile_definitions(test_study_scenario PRIVATE PKS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
pks_add_test(NAME test_study_metrics SOURCES test_study_metrics.cpp LIBS pks_study TIMEOUT 120)
pks_add_test(NAME test_study_operator SOURCES test_study_operator.cpp LIBS pks_study TIMEOUT 300)
pks_add_test(NAME test_study_determinism SOURCES test_study_determinism.cpp LIBS pks_study TIMEOUT 600)
pks_add_test(NAME test_study_ik SOURCES test_study_ik.cpp LIBS pks_study TIMEOUT 300)
pks_add_test(NAME test_study_replay SOURCES test_study_replay.cpp LIBS pks_replay TIMEOUT 600)
# The golden test of the study's trajectories: a short pks-study (2 participants, both tasks,
# every controller) whose per-controller checksums must equal tests/study/golden/ (any change
# of results, from a commit or a CPU, fails; `make study-golden` regenerates on purpose).
if(TARGET pks-study)
  add_test(NAME study_golden
           COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study_golden.py
                   --study $<TARGET_FILE:pks-study> --source ${CMAKE_SOURCE_DIR}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/golden-run)
  set_tests_properties(study_golden PROPERTIES LABELS "study;no-asan" TIMEOUT 300)
endif()
