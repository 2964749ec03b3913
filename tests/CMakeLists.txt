# SPDX-License-Identifier: MIT
# Tests (CMocka, run by CTest), one subfolder each.
pks_add_subdirectories()
