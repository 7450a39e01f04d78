#pragma once
// Errors that porepack reports to its user, one type per exit code, and debug-only assertions.
//
// User-facing checks (bad scene, bad file, bad command line) are always on and throw a typed error
// with a message that names the file, key or line and quotes the bad value. Internal invariants use
// POREPACK_ASSERT, which compiles away in release builds.
#include <cassert>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace porepack::common {

/// Base of every error porepack reports; `exit_code()` is what the command returns for it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  virtual int exit_code() const noexcept = 0;
};

/// The command line is wrong (unknown option, missing argument): exit code 2.
class UsageError : public Error {
 public:
  using Error::Error;
  int exit_code() const noexcept override { return 2; }
};

/// An input (scene, packing file, override) is wrong or refers to something that is not there;
/// also an output that would overwrite existing data without --force: exit code 3.
class InputError : public Error {
 public:
  using Error::Error;
  int exit_code() const noexcept override { return 3; }
};

/// A scene key whose value the code that uses it refuses (a check the scene parser cannot make: the field too
/// large to draw, a run-away packing, a window or box the packing cannot fill). Thrown where the check is made,
/// naming the key; `what()` is "[section] key: message". The command that read the scene adds its file (`in`).
class SettingError : public InputError {
 public:
  SettingError(std::string section, std::string key, const std::string& message)
      : InputError(fmt::format("[{}] {}: {}", section, key, message)), section_(std::move(section)), key_(std::move(key)) {}
  const std::string& section() const noexcept { return section_; }
  const std::string& key() const noexcept { return key_; }
  /// The same error, naming the scene file `source` it came from.
  InputError in(const std::string& source) const { return InputError(fmt::format("{}: {}", source, what())); }

 private:
  std::string section_, key_;
};

/// porepack itself failed (a bug, a full disk, a failed write): exit code 1.
class InternalError : public Error {
 public:
  using Error::Error;
  int exit_code() const noexcept override { return 1; }
};

/// A program porepack ran for the user failed (OpenFOAM, through a case's Allrun); its logs say why: exit code 4.
class ProgramFailed : public Error {
 public:
  using Error::Error;
  int exit_code() const noexcept override { return 4; }
};

/// The user pressed Ctrl-C (SIGINT) or sent SIGTERM: exit code 130.
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
  int exit_code() const noexcept override { return 130; }
};

/// `text` as a message may quote it: bytes that are not printable ASCII as \xNN, and at most `limit`
/// characters of it, then "...", so that a binary file named as a text one does not garble the terminal.
inline std::string quoted(const std::string& text, std::size_t limit = 80) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= limit) return out + "...";
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) out += c;
    else out += fmt::format("\\x{:02x}", u);
  }
  return out;
}

}  // namespace porepack::common

/// Always-on check of user input: throws `ErrorType` with a fmt-formatted message when `cond` fails.
#define POREPACK_CHECK(cond, ErrorType, ...)             \
  do {                                                   \
    if (!(cond)) throw ErrorType(fmt::format(__VA_ARGS__)); \
  } while (false)

/// Debug-only internal invariant; never used for anything a user can cause.
#define POREPACK_ASSERT(cond) assert(cond)
