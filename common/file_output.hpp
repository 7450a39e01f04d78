#pragma once
// Whole files written so that a full disk or a file-size limit is an error naming the file, never a
// truncated file that a later step takes for complete (issue 15, faults).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace porepack::common {

/// Writes `text` to `file`, replacing it, and checks every write and the close: a short write, ENOSPC or
/// EFBIG throws InternalError with the file and the system's reason. `executable`: a new file gets mode 0777
/// rather than 0666, less the umask. The parent folder must exist.
void write_file(const std::filesystem::path& file, std::string_view text, bool executable = false);

/// The same through a temporary file beside it (".NAME.tmp"), renamed over `file` once whole: a failed write leaves
/// `file` as it was and no temporary.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

/// Writes all of `bytes` to the open file `fd`, retrying short writes and EINTR: 0, or the errno of the write that
/// failed (ENOSPC for a write of 0 bytes, which on a regular file means no room).
int write_all(int fd, std::string_view bytes);

/// The whole text of `file`, or none if it cannot be opened.
std::optional<std::string> read_text_file(const std::filesystem::path& file);

/// The text of a failed write of `file` for an error message: the path and strerror(errno), and for a
/// full disk or a file-size limit what the user can do about it.
std::string write_failure(const std::filesystem::path& file, int error_number);

}  // namespace porepack::common
