/* SPDX-License-Identifier: MIT */
/* A library with mutable global state, to show that check_no_globals.sh detects it. */
int pks_fixture_global_counter = 1;
int pks_fixture_global_bump(void);
int pks_fixture_global_bump(void) { return ++pks_fixture_global_counter; }
