// SPDX-License-Identifier: MIT
// A deliberately bad object: proves check_symbols.sh can fail (its CTest passes only when the
// script names malloc: PASS_REGULAR_EXPRESSION, tests/core/CMakeLists.txt).
#include <cstdlib>
void* pks_fixture_allocates(std::size_t n) { return std::malloc(n); }
