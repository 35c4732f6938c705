// The pool of trial processes (sim/batch/batch.hpp, TrialPool) and the batch's interrupt
// handling: a child per trial, its line back through a pipe, its death or timeout a failed row.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/batch/batch.hpp"
#include "sim/batch/batch_files.hpp"
#include "sim/divergence_guard.hpp"
#include "sim/file_io.hpp"

namespace zerog {

using namespace batch_detail;

namespace {

// SIGINT and SIGTERM while a batch runs: stop handing out trials, keep what is finished.
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted = false;
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

InterruptScope::~InterruptScope() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

namespace {

std::string SignalText(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* text = ::strsignal(sig);
  return "signal " + std::to_string(sig) + " (" + (abbrev ? "SIG" + std::string(abbrev) : "?") +
         (text ? ", " + std::string(text) : "") + ")";
}

}  // namespace

// The pool of trial processes: each trial is run in a child forked from this (single-threaded)
// process, which sends its result line back through a pipe and exits. A child that dies (an
// assertion deep in a library, a signal) or outlives the timeout gives a "failed: …" row naming
// the signal or the time; nothing a trial does can take the batch down.
TrialPool::TrialPool(const Sweep& sweep, int jobs, double timeout_s, TrialRunner runner)
    : sweep_(sweep), jobs_(std::max(1, jobs)), timeout_s_(timeout_s), runner_(std::move(runner)) {
  if (!runner_) runner_ = [this](const SweepTrial& t) { return ResultLine(sweep_, t); };
}

namespace {
struct Child {
  pid_t pid{-1};
  int fd{-1};
  std::string out;
  const SweepTrial* trial{nullptr};
  std::chrono::steady_clock::time_point start;
  bool timed_out{false};
};

}  // namespace

bool TrialPool::Run(const std::vector<const SweepTrial*>& trials,
                    const std::function<void(const ResultRow&)>& on_row) {
  std::vector<Child> running;
  std::size_t next = 0;
  auto launch = [&](const SweepTrial* t) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      // A trial does not outlive its batch: killed with it (SIGKILL of the batch included), so
      // no orphan goes on holding the folder's lock or the cores.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(0);  // the batch ended before prctl took effect
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::close(fds[0]);
      std::string line;
      try {
        line = runner_(*t);
      } catch (const std::exception& e) {
        line = ResultLine(FailedRow(sweep_, *t, e.what()));
      }
      WriteFully(fds[1], line);  // a short write is a torn line: the parent records a failure
      ::_exit(0);                // no destructors or atexit handlers of the parent's state
    }
    ::close(fds[1]);
    running.push_back({pid, fds[0], {}, t, std::chrono::steady_clock::now(), false});
  };
  auto reap = [&](Child& c, bool keep) {
    ::close(c.fd);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!keep) return;
    std::optional<ResultRow> row;
    if (c.timed_out) {
      row = FailedRow(sweep_, *c.trial,
                      "timed out: killed after " + DivergenceGuard::Num(timeout_s_) +
                          " s (the batch's --trial-timeout)");
    } else if (WIFSIGNALED(status)) {
      row = FailedRow(sweep_, *c.trial,
                      "the trial's process died on " + SignalText(WTERMSIG(status)));
    } else {
      try {
        row = ParseResultLine(c.out);
      } catch (const std::exception&) {
        row = FailedRow(sweep_, *c.trial,
                        "the trial's process exited with status " +
                            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                            " without a result");
      }
    }
    on_row(*row);
  };
  while (next < trials.size() || !running.empty()) {
    if (g_interrupted) {
      for (Child& c : running) ::kill(c.pid, SIGKILL);
      for (Child& c : running) reap(c, false);
      return false;
    }
    while (running.size() < static_cast<std::size_t>(jobs_) && next < trials.size())
      launch(trials[next++]);
    std::vector<pollfd> fds;
    for (const Child& c : running) fds.push_back({c.fd, POLLIN, 0});
    int wait_ms = 200;  // at most: the interrupt flag and the timeouts are looked at this often
    const auto now = std::chrono::steady_clock::now();
    for (Child& c : running) {
      if (timeout_s_ <= 0 || c.timed_out) continue;
      const double left_s = timeout_s_ - std::chrono::duration<double>(now - c.start).count();
      if (left_s <= 0) {
        ::kill(c.pid, SIGKILL);
        c.timed_out = true;
      } else {
        wait_ms = std::min(wait_ms, static_cast<int>(std::ceil(left_s * 1000.0)));
      }
    }
    const int n = ::poll(fds.data(), fds.size(), wait_ms);
    if (n < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    if (n <= 0) continue;
    for (std::size_t i = fds.size(); i-- > 0;) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Child& c = running[i];
      char buf[1 << 16];
      const ssize_t got = ::read(c.fd, buf, sizeof buf);
      if (got > 0) {
        c.out.append(buf, static_cast<std::size_t>(got));
        continue;
      }
      if (got < 0 && errno == EINTR) continue;
      Child done = std::move(c);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      reap(done, true);
    }
  }
  return true;
}

}  // namespace zerog
