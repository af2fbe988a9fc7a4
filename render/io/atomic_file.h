#pragma once
// Atomic output: every file is written to a temporary file in the target's folder
// and renamed into place, so a failed or interrupted run never leaves a truncated
// file and never clobbers a good one.
#include <functional>
#include <string>

namespace fluorosim {

// Calls write(tempPath) and renames the temporary file to path on success. On
// any exception, or a SIGINT/SIGTERM while writing, the temporary file is removed
// and the old file (if any) is left untouched.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tempPath)>& write);

// Writes bytes to path atomically (fsync before rename).
void writeFileAtomically(const std::string& path, const std::string& bytes);

// Installs the SIGINT/SIGTERM handler that removes temporary files in flight.
void installInterruptCleanup();

}  // namespace fluorosim
