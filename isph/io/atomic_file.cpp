#include "isph/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

#include <cerrno>
#include <csignal>
#include <string>

#include <unistd.h>

namespace isph {

void write_atomically(const std::filesystem::path &target,
                      const std::function<void(const std::filesystem::path &)> &write) {
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  std::filesystem::path temporary = target;
  temporary += ".tmp." + std::to_string(::getpid());
  try {
    write(temporary);
    std::filesystem::rename(temporary, target);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

std::size_t remove_stale_temporaries(const std::filesystem::path &directory) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto &entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    const auto mark = name.rfind(".tmp.");
    if (mark == std::string::npos || mark + 5 >= name.size() ||
        name.find_first_not_of("0123456789", mark + 5) != std::string::npos || name.size() - mark - 5 > 9)
      continue;
    const pid_t writer = static_cast<pid_t>(std::stol(name.substr(mark + 5)));
    if (writer == ::getpid() || ::kill(writer, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code ignored;
    removed += std::filesystem::remove(entry.path(), ignored);
  }
  return removed;
}

void write_text_atomically(const std::filesystem::path &target, const std::string &content) {
  write_atomically(target, [&](const std::filesystem::path &temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

}  // namespace isph
