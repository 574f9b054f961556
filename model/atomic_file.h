#pragma once
/// @file
/// Output files are never left half-written: they are written to a temporary file in the same
/// folder, flushed, then renamed over the target.

#include <functional>
#include <iosfwd>
#include <string>

namespace model {

/// Calls `write` on a stream to a temporary file beside `path`, then renames it to `path`.
/// On any failure (the writer throws, the stream fails) the temporary file is removed, `path` is
/// left as it was, and std::runtime_error names the file. `binary` opens the stream in binary mode.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

}  // namespace model
