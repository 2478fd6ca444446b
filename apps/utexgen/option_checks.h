#pragma once
// Range checks for numeric command-line options, with messages a user can read: the value as
// typed (cut to 24 characters, so a 309-digit number does not flood the terminal) and the range.
//   --cache-mib: must be a whole number from 16 to 1048576, not '99999999999999999999...'

#include <string>

#include <CLI/CLI.hpp>

namespace utx::app {

// A whole number in [lo, hi] (decimal digits with an optional '-'; no exponent, no fraction).
CLI::Validator whole_number(long long lo, long long hi);
// A finite number in [lo, hi].
CLI::Validator real_number(double lo, double hi);
// --holdout K: 0 (off) or 2..1000; 1 would hold out every photo.
CLI::Validator holdout_count();

}  // namespace utx::app
