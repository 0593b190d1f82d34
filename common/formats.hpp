// The versions of the files a run leaves and the trial result, and their conversion on read
// (docs/formats.md has every version of every file). Each record carries
//   "format": {"name": "gaitswarm.history", "version": 3}
// with the name of its kind (gaitswarm.history for a line of history.jsonl, gaitswarm.best for
// best.json, gaitswarm.checkpoint for checkpoint.json, gaitswarm.trial for a line of
// `gaitswarm-agent trial --json`). A record written before the key existed is recognised by what
// it holds. Readers pass every record through upgrade(), which returns it in today's version or
// refuses it (a newer version, another kind, not a record at all) with a message naming the file,
// its version and the versions this program reads.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gs::formats {

/// The kinds of record that carry a format.
enum class Kind { history, best, checkpoint, trial };

/// A record this program cannot read: its message names the file, its kind and version, and the
/// versions read.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The format name of `kind`, e.g. "gaitswarm.history".
[[nodiscard]] std::string_view name_of(Kind kind);

/// The version written today: history 3, best 3, checkpoint 3, trial 2.
[[nodiscard]] int current_version(Kind kind);

/// The "format" object of `kind` at its current version.
[[nodiscard]] nlohmann::json format_of(Kind kind);

/// Adds today's "format" key of `kind` to `record` (an object).
void stamp(nlohmann::json& record, Kind kind);

/// The version of `record`: its "format" key's, or, for a record written before that key, the
/// version its keys give (docs/formats.md). Throws FormatError naming `where` when `record` is not
/// an object, its format names another kind, or it does not look like a record of `kind`.
[[nodiscard]] int version_of(const nlohmann::json& record, Kind kind, std::string_view where);

/// `record` converted to the current version of `kind` (version 1 history's minimised values
/// become the objective's sense, and so on; docs/formats.md), with today's "format" key. A
/// current record comes back as it is. Throws FormatError naming `where` (the file, and the line
/// for history.jsonl), the record's version and the versions read, for a version newer than
/// current_version(kind) or a record that is not of `kind`.
[[nodiscard]] nlohmann::json upgrade(nlohmann::json record, Kind kind, std::string_view where);

}  // namespace gs::formats
