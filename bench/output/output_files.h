#pragma once

// Writing result files so that nothing a user ran is lost or left half written, and reading
// them back.

#include <filesystem>
#include <string>

namespace ecaif::bench {

// Writes `content` to `path` atomically: into a temporary file beside it, flushed to disk, then
// renamed over `path`. A reader sees the old file or the new one, never a part. Throws
// std::runtime_error naming the path and the system's reason when any step fails (the
// temporary file is removed).
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// Returns the whole content of the file at `path`, bytes as they are. Throws std::runtime_error
// "PATH: cannot be read" when it cannot be opened.
std::string ReadFileText(const std::filesystem::path& path);

// Returns a temporary path beside `path` for a file that will be renamed onto it.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

// Renames `from` onto `to` atomically; throws std::runtime_error naming both on failure.
void RenameAtomically(const std::filesystem::path& from, const std::filesystem::path& to);

// Creates `dir` when missing and checks that a file can be created in it (a probe file that is
// removed again). Throws std::runtime_error "DIR: cannot be written (reason)" otherwise.
void PrepareOutputDir(const std::filesystem::path& dir);

}  // namespace ecaif::bench
