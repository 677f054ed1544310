#pragma once
// Atomic result files: content goes to a temporary file beside the target, which is renamed over
// the target only once it is complete, so a crash never leaves a half-written result behind.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace aerohopf {

/// Writes `path` atomically: `writer` fills a stream opened on a temporary file, which is
/// flushed, checked and renamed to `path`. Throws aerohopf::Error on any I/O failure, leaving an
/// existing `path` untouched.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                           bool binary = false);

/// Convenience: writes a string atomically.
void write_text_atomically(const std::string& path, const std::string& text);

/// Creates a directory (and parents); throws aerohopf::Error naming it on failure.
void make_directories(const std::string& dir);

/// Makes `dir` ready for a command's results, once its inputs have been read and checked: creates
/// it, checks that a file can be written there (so that a read-only --out fails before the solve,
/// not after), removes the temporaries that a killed run left (`*.tmp.PID` of a process that no
/// longer runs) and removes this command's earlier results `earlier` (files or folders, relative to
/// `dir`; a name ending in '*' is a prefix), so that the folder never holds two runs' files side
/// by side.
void start_results(const std::string& dir, const std::vector<std::string>& earlier);

}  // namespace aerohopf
