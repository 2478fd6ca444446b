#pragma once
// Tile grids on the command line ("4x3"), shared by `utexgen tile --grid` and `utexgen synth --tiles`.

#include <string>

namespace utx::app {

// Parses "NXxNY" (or "NXXNY") into nx, ny; false if the text is anything else. Range checks are
// the caller's.
bool parse_grid(const std::string& text, int& nx, int& ny);

}  // namespace utx::app
