#pragma once
// Atomic, checked file output: everything is written to a uniquely named temporary file in the
// target's folder, every write is checked (a short write, a full disk or a file-size limit is an
// error naming the file and the system's cause), the data is flushed to the disk (fsync) and only
// then renamed over the target; the folder is synced after the rename. A failure leaves no partial
// file behind. FileStamp (size + checksum) is the completion record a cache keeps beside a product,
// so a product is verified before it is reused.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace utx::core {

class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Size and checksum of a file's bytes (core/hash.h, Fnv1a64 from kManifestBasis; core::to_hex
// writes it).
struct FileStamp {
  std::uint64_t size = 0;
  std::uint64_t checksum = 0;
  bool operator==(const FileStamp&) const = default;
};

// A unique name next to `target` (same folder, so the final rename stays on one file system):
// <stem>.tmp<pid>_<n><extension>. The extension is kept last so extension-driven writers (OIIO)
// still pick the format.
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

// Whether a file name has the form temporary_sibling gives. Only a process that owns the folder
// (it holds the output lock) may take such a file for the leftover of a killed process.
bool is_temporary_name(const std::string& filename);

// Whether a finished file is forced to the disk before it is renamed into place. Unsynced is for
// caches whose every read is checked against checksums of their own (decoded photos): a file a
// power cut tore is then found and rebuilt, and the sync would cost more than the data is worth.
enum class Durability { Synced, Unsynced };

// Calls `write` with a binary stream on a temporary file, then syncs and renames it to `target`.
// If `write` throws or any write fails, the temporary file is removed and the exception
// propagates (failed writes become FileWriteError: "cannot write 'TARGET': No space left on
// device").
void write_file_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write,
                           Durability durability = Durability::Synced);

// The same, also checksumming the bytes on their way (FNV-1a goes a byte at a time, so only where
// the stamp is kept as a completion record), and returning their stamp.
FileStamp write_file_atomically_stamped(const std::filesystem::path& target,
                                        const std::function<void(std::ostream&)>& write);

// Syncs a finished temporary file (written by another library, e.g. OIIO) to the disk and renames
// it over `target`; removes it and throws FileWriteError naming the cause on failure.
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target);

// The stamp of a file as it is on disk now; nullopt if it cannot be read.
std::optional<FileStamp> stamp_of_file(const std::filesystem::path& file);

}  // namespace utx::core
