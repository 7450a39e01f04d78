#pragma once
// Programs porepack runs (a case's Allrun), stopped with porepack: Ctrl-C or SIGTERM to porepack ends
// the program and everything it started.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace porepack::common {

/// Runs `argv` (argv[0] looked up on PATH) in `dir`, with porepack's stdout and stderr, in a process
/// group of its own, and returns its exit code (128 + the signal that ended it). If porepack is asked to
/// stop meanwhile (common::interrupt_requested), the group gets SIGTERM (SIGKILL 10 s later), and
/// common::Interrupted is thrown once it has ended. A program that cannot be started is an InternalError.
/// `every_second`, if given, is called about once a second while the program runs (to report its progress).
int run_program(const std::filesystem::path& dir, const std::vector<std::string>& argv,
                const std::function<void()>& every_second = {});

}  // namespace porepack::common
