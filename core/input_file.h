#pragma once
// An input file is read only when it is what it claims to be: a regular file. A FIFO or a device
// blocks the open or never ends, a folder reads as an empty file, a symbolic link that loops makes
// a library fail with a message that names no file; each is refused, saying what it is, before
// anything opens it. Small files read whole (scene.json, tiles.json) are measured before their
// first byte is read, so a wrong path to a huge file costs nothing. Only POSIX and the standard
// library, so every layer can use it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace utx::core {

// Empty when `path` is a regular file or a symbolic link to one. Otherwise what it is instead, as
// a phrase to follow the file's name in a message: "does not exist", "is a folder, not a file",
// "is a FIFO (named pipe), not a regular file", "is a symbolic link that loops (...)", ...
std::string input_file_problem(const std::filesystem::path& path);

// Reads the regular file `path` whole into `text`, or returns what prevents it (a phrase as
// above; "is N bytes, more than the limit of M bytes" for a larger file, checked before reading).
std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string& text);

// Where the last byte that no text file holds (NUL, or a control character other than the white
// space ones) lies among the last `tail_bytes` bytes of the regular file `path`, as an offset from
// the start; nullopt when there is none or the file cannot be read. Lets a text reader refuse a
// file whose end is binary (a text file with gigabytes of zeros appended) before reading it.
std::optional<std::uintmax_t> binary_byte_near_end(const std::filesystem::path& path, std::size_t tail_bytes);

}  // namespace utx::core
