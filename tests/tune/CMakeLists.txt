# SPDX-License-Identifier: MIT
# tests/tune: the reward weights file and its C-ABI parser (pks_reward_parse), the generated
# firmware initialiser (tuning/predikcs_reward_tuned.h), and pks-tune (tools/tune).

# C99 black box: predikcs.h and the committed tuned initialiser only.
pks_add_test(NAME test_reward_text SOURCES test_reward_text.c LIBS predikcs TIMEOUT 60)
target_include_directories(test_reward_text PRIVATE ${CMAKE_SOURCE_DIR}/tuning ${CMAKE_SOURCE_DIR}/tests/capi)

# pks-tune in quick mode (deterministic bytes for a seed), the file round trip, the study's
# `weights FILE` key.
pks_add_test(NAME test_tune SOURCES test_tune.cpp LIBS pks_tune TIMEOUT 300)
target_compile_definitions(test_tune PRIVATE PKS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
