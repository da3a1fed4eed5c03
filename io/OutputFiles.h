/** @file
Atomic output files: nothing is ever left half-written under a final name. */
#pragma once

#include <string>

namespace amt {

/** Writes `content` to `path` through `path.tmp.<pid>` and a rename, so a
reader sees either the old file or the complete new one. Throws
std::runtime_error naming the path on any I/O failure. */
void writeFileAtomically(const std::string& path, const std::string& content);

/** Creates a directory (and parents) or throws naming it. */
void ensureDirectory(const std::string& dir);

}  // namespace amt
