// Errors that name a library parameter instead of a tool's option.
#pragma once

#include "core/error.h"

namespace strata {

/// A library parameter that is out of range or unknown. source() names the parameter as the
/// API spells it ("MethodParams::k", "method"), never a tool's option: a tool maps it to its
/// own option (tools/common/cli_options.h) when it prints the error.
class ParameterError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace strata
