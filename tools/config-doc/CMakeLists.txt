# SPDX-License-Identifier: MIT
# pks-config-doc: the parameter list of docs/c-api.md, rendered from the configuration table
# (capi/config/pks_config_table.h). `make config-doc` rewrites the list in place; test
# capi_doc_config_table (tests/capi) fails when docs/c-api.md's copy differs from the table.
add_executable(pks-config-doc pks_config_doc.c)
set_target_properties(pks-config-doc PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(pks-config-doc PRIVATE ${PKS_WARNINGS})
target_link_libraries(pks-config-doc PRIVATE pks_config_table)
