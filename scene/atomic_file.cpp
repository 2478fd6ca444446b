#include "scene/atomic_file.h"

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

namespace utx::scene {

std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  // The extension is kept last so that extension-driven writers (OIIO) still pick the format.
  const std::string unique = ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::filesystem::path temp = target;
  temp.replace_filename(target.stem().string() + unique + target.extension().string());
  return temp;
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw FileWriteError("cannot write '" + target.string() + "': rename of the temporary file failed");
  }
}

void write_file_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path temp = temporary_sibling(target);
  try {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileWriteError("cannot write '" + target.string() + "': cannot create a file in its folder");
    write(out);
    out.flush();
    if (!out) throw FileWriteError("cannot write '" + target.string() + "': write failed (disk full?)");
    out.close();
    if (out.fail()) throw FileWriteError("cannot write '" + target.string() + "': closing the file failed");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  commit_temporary(temp, target);
}

}  // namespace utx::scene
