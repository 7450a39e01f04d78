#include "common/subprocess.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>

#include "common/error.hpp"
#include "common/interrupt.hpp"

namespace porepack::common {

int run_program(const std::filesystem::path& dir, const std::vector<std::string>& argv, const std::function<void()>& every_second) {
  POREPACK_ASSERT(!argv.empty());
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string where = dir.string();
  std::fflush(nullptr);  // what porepack printed comes before the program's lines
  const pid_t pid = fork();
  if (pid < 0) throw InternalError(fmt::format("cannot start {}: {}", argv[0], std::strerror(errno)));
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(where.c_str()) != 0) {
      std::fprintf(stderr, "porepack: cannot enter %s: %s\n", where.c_str(), std::strerror(errno));
      _exit(127);
    }
    execvp(args[0], args.data());
    std::fprintf(stderr, "porepack: cannot run %s in %s: %s\n", args[0], where.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also here: no signal may reach the group before the child has made it
  using clock = std::chrono::steady_clock;
  std::optional<clock::time_point> stopping;
  auto last_tick = clock::now();
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw InternalError(fmt::format("waiting for {}: {}", argv[0], std::strerror(errno)));
    if (interrupt_requested()) {
      if (!stopping) {
        kill(-pid, SIGTERM);
        stopping = clock::now();
      } else if (clock::now() - *stopping > std::chrono::seconds(10)) {
        kill(-pid, SIGKILL);
      }
    }
    if (every_second && !stopping && clock::now() - last_tick >= std::chrono::seconds(1)) {
      last_tick = clock::now();
      every_second();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (stopping) {
    kill(-pid, SIGTERM);  // what the program started and left behind
    throw Interrupted();
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace porepack::common
