// Parameter types as the host names them (schema.cpp, which also writes the models'
// JSON schemas); the descriptor checks use them too.
#pragma once

#include <wetbed/plugin_abi.h>

namespace wetbed::host {

// "number", "integer", ...; nullptr for a value outside wb_param_type (a plugin's bug).
const char *param_type_name(int t);
// The types that carry a [min, max] range.
bool is_numeric_type(wb_param_type t);

}  // namespace wetbed::host
