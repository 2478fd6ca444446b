#pragma once
// The output folder of `utexgen run`: checked and created before any work, locked for the
// duration of the run, and cleared of what a killed run left behind.
//
// The lock is OUT/.utexgen.lock, held with flock(2) and holding "pid P host H since T" of its
// holder. The kernel releases it when the holder dies however it dies, so a lock file left by a
// dead process is simply taken over; a live holder makes a second run stop (exit 2) naming it.
// While the lock is held no other run writes in OUT, so every staging folder and temporary file
// found there is the leftover of a killed run and is removed.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace utx::app {

// A problem with the output folder; `exit_code` is 2 for invalid input (--out names a file, the
// folder is in use), 1 for a failure of the system (permission, read-only, full disk).
class OutputFolderError : public std::runtime_error {
 public:
  OutputFolderError(int exit_code, const std::string& message) : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

inline constexpr const char* kLockFileName = ".utexgen.lock";

class OutputLock {
 public:
  // Creates `out` if needed and takes its lock; throws OutputFolderError.
  explicit OutputLock(const std::filesystem::path& out);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  // The holder line of a dead process whose lock file was taken over; empty if none.
  const std::string& taken_over_from() const { return taken_over_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::string taken_over_;
};

// Creates each folder (and its parents); throws OutputFolderError naming the folder and the cause.
void create_output_folders(const std::vector<std::filesystem::path>& folders);

// Removes the staging folders and temporary files of killed runs under `out` (only call with the
// lock held). Returns what was removed.
std::vector<std::filesystem::path> remove_leftovers(const std::filesystem::path& out);

}  // namespace utx::app
