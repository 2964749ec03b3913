pks_add_test(NAME test_core_math SOURCES test_core_math.cpp LIBS pks_core)
