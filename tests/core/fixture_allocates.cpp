// SPDX-License-Identifier: MIT
// A deliberately bad object: proves check_symbols.sh can fail (its CTest is WILL_FAIL).
#include <cstdlib>
void* pks_fixture_allocates(std::size_t n) { return std::malloc(n); }
