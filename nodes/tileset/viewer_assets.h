#pragma once
// The viewer's own files, built into the program from the project's viewer/ folder.

#include <string>

namespace utx::nodes::tileset {

std::string viewer_index_html();
std::string viewer_script();

}  // namespace utx::nodes::tileset
