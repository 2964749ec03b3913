/* SPDX-License-Identifier: MIT */
/* One way to include CMocka from C and C++ test files.
 * Include it after every C++ standard header: CMocka's fail() macro collides with
 * std::basic_ios::fail(). Debian's cmocka.h has no extern "C" of its own. */
#ifndef PKS_TESTS_CMOCKA_H
#define PKS_TESTS_CMOCKA_H
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#ifdef __cplusplus
extern "C" {
#endif
#include <cmocka.h>
#ifdef __cplusplus
}
#endif
#endif
