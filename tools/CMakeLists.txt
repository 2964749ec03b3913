# SPDX-License-Identifier: MIT
# Offline programs, one subfolder each.
pks_add_subdirectories()
