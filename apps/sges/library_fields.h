// Which flags set the option fields that the library's messages name, so that a refusal of the library's
// can be traced to the flag, and to the config file that gave its value.
#pragma once

#include <string>
#include <vector>

namespace sges::cli {

/// Returns the flags whose values set the library fields message names, in the order it names them.
///
/// message is a library refusal ("SelfGuidedOptions: warmup (Tw) = 3 must be >= subspace_dim (k) = 5" gives
/// --warmup, --k; "step: unknown value 'x' ..." gives --step); fields no flag sets are left out.
std::vector<std::string> FlagsOfFieldsIn(const std::string& message);

/// Returns what the command line puts before a library refusal: the flags that set the fields message names
/// and that it does not mention already ("--warmup, --k: "); if there are none, nothing for a message that
/// starts with its flag ("--cmaes-pop: ...") and "invalid option: " for any other.
std::string RefusalPrefix(const std::string& message);

}  // namespace sges::cli
