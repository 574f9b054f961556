#pragma once
/// @file
/// Where the data bundled with primgrasp (hands, arms, models, worlds) is found at run time, so
/// that an installed binary, library or Python module finds <prefix>/share/primgrasp and a build
/// tree finds the source tree's data/.

#include <string>
#include <vector>

namespace model {

/// The folders that may hold the bundled data, in the order they are tried: $PRIMGRASP_DATA_DIR
/// when set; for the file this code is linked into (the executable, a shared library or the
/// Python module) and each folder above it, <folder>/share/primgrasp; <that file's
/// folder>/../data; the source tree's data/.
std::vector<std::string> DataDirCandidates();

/// <data dir>/`relative` for the first candidate data dir where it holds the file `marker`
/// (e.g. "hands/barrett" and "hand.urdf"). Throws std::runtime_error naming `what` and every
/// folder tried when none does.
std::string FindBundledDir(const std::string& relative, const std::string& marker,
                           const std::string& what);

}  // namespace model
