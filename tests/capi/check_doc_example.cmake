# SPDX-License-Identifier: MIT
# Fails unless DOC contains EXAMPLE verbatim (the documented loop is the tested one).
file(READ ${DOC} doc)
file(READ ${EXAMPLE} example)
string(FIND "${doc}" "${example}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOC} does not contain ${EXAMPLE} verbatim: paste it again")
endif()
message("ok: ${DOC} shows ${EXAMPLE} verbatim")
