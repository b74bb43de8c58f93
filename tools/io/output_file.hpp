// Writing results: a failed write is an error the programs report (exit 2),
// never a silent success. Host only.
#pragma once

#include <string>
#include <vector>

namespace handplan::io {

// True when both paths name one existing file (the same device and inode).
bool same_file(const std::string& a, const std::string& b);

// Writes `text` to `path` (created or truncated) and returns "" or what went
// wrong: a directory, a FIFO without a reader (the file is opened with
// O_NONBLOCK, so this never waits), a full device, or one of `protected_files`
// (the inputs a run read: `plan X --out X` must not overwrite the scenario).
std::string write_text_file(const std::string& path, const std::string& text,
                            const std::vector<std::string>& protected_files = {});

// Flushes stdout (std::cout and stdio alike); false when anything written to
// it was lost (a full device, a closed pipe).
bool flush_stdout();

}  // namespace handplan::io
