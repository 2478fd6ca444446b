#pragma once
// Atomic file output: everything is written to a temporary file in the target's folder, which is
// renamed over the target only once it is complete. A failure leaves no partial file behind.

#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>

namespace utx::scene {

class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A unique name next to `target` (same folder, so the final rename stays on one file system).
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

// Calls `write` with a binary stream on a temporary file, then renames it to `target`. If `write`
// throws or the stream fails, the temporary file is removed and the exception propagates
// (stream failures become FileWriteError naming `target`).
void write_file_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write);

// Renames a finished temporary file over `target`; removes it and throws FileWriteError on failure.
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace utx::scene
