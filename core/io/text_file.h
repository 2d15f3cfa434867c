// Whole text files in and out, with errors that name the path.
#pragma once

#include <string>

#include "core/util/status.h"

namespace sfsat {

// OK when path names a regular file (symbolic links followed). Otherwise an error
// naming the path and what it is instead: missing, a directory, a device, pipe or
// socket, or not examinable (a symbolic-link loop, a permission). Never throws.
Status CheckRegularFile(const std::string& path);
// As CheckRegularFile, but OK for a missing path as well, so that a reader keeps
// its own "cannot open" message for that case. Called before opening a file
// whose whole content is read (a device such as /dev/zero never ends).
Status CheckNotSpecialFile(const std::string& path);
// OK when path names a folder (symbolic links followed). Otherwise an error naming
// the path, what it is instead and what was expected: "<path>: not found (expected
// a <what> folder)", "<path>: is a file, expected a <what> folder". Never throws.
Status CheckFolder(const std::string& path, const std::string& what);
// True when path names a regular file; false for anything else, including paths
// that cannot be examined. Never throws.
bool IsRegularFile(const std::string& path);
// True when path names a directory; false otherwise. Never throws.
bool IsDirectory(const std::string& path);

// Writes text to path (binary, truncating). The text is complete before the file
// is opened, so a caller that builds it first never leaves a partial file behind
// for a failure while building. A failed or short write is an error.
Status WriteTextFile(const std::string& path, const std::string& text);
// As WriteTextFile, through path + ".tmp" and a rename, so a reader sees either
// the old file or the whole new one. A failed or short write (a full disk) is an
// error naming path, and removes the temporary file.
Status WriteTextFileAtomically(const std::string& path, const std::string& text);
// Reads a whole file; refuses anything but a regular file (CheckNotSpecialFile).
StatusOr<std::string> ReadTextFile(const std::string& path);

}  // namespace sfsat
