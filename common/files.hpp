// Files that readers must never see half-written (best.json, checkpoint.json, history.jsonl,
// port files): written whole to PATH.tmp, then renamed over PATH (a rename within one folder is
// atomic on POSIX file systems, so a reader sees the old file or the new one).
#pragma once

#include <filesystem>
#include <string_view>

namespace gs::files {

/// Writes `text` to `path` through `path`.tmp and a rename. Throws std::runtime_error naming the
/// file when it cannot be written or renamed (the old file, if any, is then left as it was).
void write_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace gs::files
