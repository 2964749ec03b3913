// SPDX-License-Identifier: MIT
// Compiles every controller of both profiles inside core/'s own flags (-fno-exceptions
// -fno-rtti -Werror), so that the symbol check sees all of their code.
#include "pks/controller.hpp"

namespace pks {
template class Controller<ProfileDesktop>;
template class Controller<ProfileMcu>;
}  // namespace pks
