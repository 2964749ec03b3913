# SPDX-License-Identifier: MIT
pks_add_test(NAME test_core_math SOURCES test_core_math.cpp LIBS pks_core)
pks_add_test(NAME test_plant SOURCES test_plant.cpp LIBS pks_core)
pks_add_test(NAME test_rng SOURCES test_rng.cpp LIBS pks_core)
# The gamepad operator model: one mode at a time, pre-pose then goal, goal inference.
pks_add_test(NAME test_operator_model SOURCES test_operator_model.cpp LIBS pks_core)

# Link-symbol check of the no-allocation libraries, and a fixture proving the check can fail.
add_library(pks_fixture_allocates STATIC fixture_allocates.cpp)
add_test(NAME check_symbols_core
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:pks_core> $<TARGET_FILE:pks_robots>)
add_test(NAME check_symbols_detects_malloc
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:pks_fixture_allocates>)
# Passes only when the script names malloc as forbidden (a missing file would not match).
set_tests_properties(check_symbols_detects_malloc PROPERTIES PASS_REGULAR_EXPRESSION "forbidden symbols:[\r\n ]+malloc")

# 100,000 random cycles per controller in the release build; the sanitizer build runs 5,000
# (the same code paths, ten times slower per cycle).
if(PKS_SANITIZE)
  set(PKS_PROPERTY_CYCLES 5000)
else()
  set(PKS_PROPERTY_CYCLES 100000)
endif()
pks_add_test(NAME test_controllers SOURCES test_controllers.cpp LIBS pks_core pks_robots
             ARGS ${PKS_PROPERTY_CYCLES} TIMEOUT 1500)
pks_add_test(NAME test_no_malloc SOURCES test_no_malloc.cpp ../common/alloc_guard.c
             LIBS pks_core pks_robots LABELS no-asan)
# PrediKCT's shared-work tree against the straightforward reference build, bit for bit.
# The PrediKCS rollout lanes against the one-rollout-at-a-time search, bit for bit.
pks_add_test(NAME test_lanes SOURCES test_lanes.cpp LIBS pks_core pks_robots TIMEOUT 900)
pks_add_test(NAME test_predikct SOURCES test_predikct.cpp LIBS pks_core pks_robots TIMEOUT 900)
# The constraint-aware executor (Saturation in the Null Space): the Task 1 trap, properties at
# volume against an independent oracle (JacobiSVD + bisection), the presets that use it.
pks_add_test(NAME test_executor SOURCES test_executor.cpp LIBS pks_core pks_robots
             ARGS ${PKS_PROPERTY_CYCLES} TIMEOUT 900)
