#include "common/file_output.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "common/error.hpp"

namespace porepack::common {

std::string write_failure(const std::filesystem::path& file, int error_number) {
  std::string why = std::strerror(error_number);
  if (error_number == ENOSPC || error_number == EDQUOT) why += "; free some space or write elsewhere (-o)";
  if (error_number == EFBIG) why += "; the file size limit (ulimit -f) is too small for it";
  return fmt::format("cannot write '{}': {}", file.string(), why);
}

void write_file(const std::filesystem::path& file, std::string_view text, bool executable) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, executable ? 0777 : 0666);
  if (fd < 0) throw InternalError(write_failure(file, errno));
  if (const int e = write_all(fd, text); e != 0) {
    ::close(fd);
    throw InternalError(write_failure(file, e));
  }
  if (::close(fd) != 0) throw InternalError(write_failure(file, errno));
}

int write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;  // a write of 0 bytes to a regular file means no room
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  const std::filesystem::path temp = file.parent_path() / fmt::format(".{}.tmp", file.filename().string());
  try {
    write_file(temp, text);
  } catch (const Error&) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  std::filesystem::rename(temp, file);
}

std::optional<std::string> read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace porepack::common
