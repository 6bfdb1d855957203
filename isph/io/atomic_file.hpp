#pragma once
// Output files appear complete or not at all: everything is written to a temporary file in the
// same directory and renamed over the target (rename is atomic on POSIX file systems), so an
// interrupted run never leaves a truncated snapshot, checkpoint or summary behind.
#include <filesystem>
#include <functional>
#include <string>

namespace isph {

/// Calls write(temporary_path), then renames the temporary over `target`. On failure the
/// temporary is removed and the target is untouched.
void write_atomically(const std::filesystem::path &target,
                      const std::function<void(const std::filesystem::path &)> &write);

/// Removes the temporaries (`NAME.tmp.PID`) that a process killed while writing left in `directory`
/// (not recursively), those of processes no longer alive; returns how many. A live writer's are kept.
std::size_t remove_stale_temporaries(const std::filesystem::path &directory);

/// write_atomically for text content.
void write_text_atomically(const std::filesystem::path &target, const std::string &content);

}  // namespace isph
