#include "test_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <optional>

#include <fmt/format.h>

extern char** environ;

namespace vecusim::cli {
namespace {

using Clock = std::chrono::steady_clock;

// SIGINT and SIGTERM while the runs go on. From the terminal every run gets its own; one
// sent to this process alone (kill <pid>, si_code SI_USER) is passed on by the loop.
volatile std::sig_atomic_t first_signal = 0;
volatile std::sig_atomic_t signals_from_user = 0;
extern "C" void note_interrupt(int signal, siginfo_t* info, void*) {
  if (first_signal == 0) first_signal = signal;
  if (info != nullptr && (info->si_code == SI_USER || info->si_code == SI_QUEUE))
    signals_from_user = signals_from_user + 1;
}

class InterruptNotes {
 public:
  InterruptNotes() {
    first_signal = 0;
    signals_from_user = 0;
    struct sigaction action {};
    action.sa_sigaction = &note_interrupt;
    action.sa_flags = SA_RESTART | SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    if (old_int_.sa_handler == SIG_IGN) sigaction(SIGINT, &old_int_, nullptr);  // as the shell meant
  }
  ~InterruptNotes() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptNotes(const InterruptNotes&) = delete;
  InterruptNotes& operator=(const InterruptNotes&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

struct Running {
  std::size_t index;
  pid_t pid;
  int pidfd;  // -1 where the kernel has no pidfd_open: then it is polled
  Clock::time_point start;
  std::string started_at;
};

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Starts one run: its folder ready (an earlier run's summary removed, so that a run that
// writes none, such as an invalid scenario, is not read as that one), its output into run.log.
std::optional<Running> start(const std::filesystem::path& executable, const RunJob& job, std::size_t index,
                             std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(job.out, ec);
  if (ec) {
    error = fmt::format("cannot make the result folder {}: {}", job.out.string(), ec.message());
    return std::nullopt;
  }
  std::filesystem::remove(job.out / "summary.json", ec);

  std::vector<std::string> args = {executable.string(), "run",    job.scenario.string(), "--out",
                                   job.out.string(),    "--quiet"};
  for (const std::string& o : job.overrides) {
    args.emplace_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string log = (job.out / run_log_name).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  Running r{index, -1, -1, Clock::now(), utc_timestamp_now()};
  const int failed = posix_spawn(&r.pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (failed != 0) {
    error = fmt::format("cannot start {}: {}", executable.string(), std::strerror(failed));
    return std::nullopt;
  }
  r.pidfd = static_cast<int>(syscall(SYS_pidfd_open, r.pid, 0));
  return r;
}

// Sleeps until a run may have ended, at most a quarter of a second (to look at interrupts).
void wait_for_any(const std::vector<Running>& running) {
  std::vector<pollfd> fds;
  bool unpolled = false;
  for (const Running& r : running) {
    if (r.pidfd >= 0)
      fds.push_back({r.pidfd, POLLIN, 0});
    else
      unpolled = true;
  }
  poll(fds.data(), fds.size(), unpolled ? 20 : 250);  // EINTR: a signal came, the loop looks at it
}

}  // namespace

std::string utc_timestamp_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

int run_all(const std::filesystem::path& executable, const std::vector<RunJob>& jobs, unsigned workers,
            const OnRunEnd& on_end) {
  const InterruptNotes notes;
  std::vector<Running> running;
  std::size_t next = 0;
  int forwarded = 0;
  while (true) {
    while (first_signal == 0 && next < jobs.size() && running.size() < std::max(1U, workers)) {
      std::string error;
      if (auto r = start(executable, jobs[next], next, error)) {
        running.push_back(std::move(*r));
      } else {
        RunEnd end;
        end.started = false;
        end.start_error = error;
        end.started_at = utc_timestamp_now();
        on_end(next, end);
      }
      ++next;
    }
    if (running.empty()) break;
    wait_for_any(running);
    for (; forwarded < signals_from_user; ++forwarded)
      for (const Running& r : running) kill(r.pid, first_signal);

    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = waitpid(it->pid, &status, WNOHANG);
      if (done != it->pid) {
        ++it;
        continue;
      }
      if (it->pidfd >= 0) close(it->pidfd);
      RunEnd end;
      end.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      end.wall_time_s = seconds_since(it->start);
      end.started_at = it->started_at;
      const std::size_t index = it->index;
      it = running.erase(it);
      on_end(index, end);
    }
  }
  for (; next < jobs.size(); ++next) {  // kept from starting by an interrupt
    RunEnd end;
    end.started = false;
    end.start_error = fmt::format("not run: interrupted by {}", first_signal == SIGTERM ? "SIGTERM" : "SIGINT");
    on_end(next, end);
  }
  return first_signal;
}

}  // namespace vecusim::cli
