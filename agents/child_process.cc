#include "agents/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace ecaif::agents {
namespace {

// closes `fd` when it is open and marks it closed
void Close(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

std::runtime_error SystemError(const std::string& what) {
  return std::runtime_error("cannot start the agent process: " + what + ": " +
                            std::strerror(errno));
}

}  // namespace

ChildProcess::ChildProcess(const std::string& command) {
  static std::once_flag ignore_sigpipe;
  std::call_once(ignore_sigpipe, [] { std::signal(SIGPIPE, SIG_IGN); });
  // close-on-exec, so that no other child inherits this one's pipes
  int in[2];
  int out[2];
  if (::pipe2(in, O_CLOEXEC) != 0) throw SystemError("pipe");
  if (::pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw SystemError("pipe");
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    throw SystemError("fork");
  }
  if (pid_ == 0) {
    // the child: only async-signal-safe calls until exec
    // a process group of its own, so that a kill reaches whatever the shell started
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    ::dup2(in[0], STDIN_FILENO);
    ::dup2(out[1], STDOUT_FILENO);
    ::signal(SIGPIPE, SIG_DFL);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // as the child does, whichever runs first
  ::close(in[0]);
  ::close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
}

ChildProcess::~ChildProcess() {
  Close(&to_child_);
  Close(&from_child_);
  Kill();
}

bool ChildProcess::WriteLine(const std::string& line) {
  if (to_child_ < 0) return false;
  const std::string data = line + "\n";
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(to_child_, data.data() + written, data.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Close(&to_child_);
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return true;
}

ReadEnd ChildProcess::ReadLine(std::chrono::steady_clock::time_point deadline, std::string* line) {
  using Clock = std::chrono::steady_clock;
  while (true) {
    const std::size_t end = buffer_.find('\n');
    if (end != std::string::npos) {
      *line = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      return ReadEnd::kLine;
    }
    if (buffer_.size() > kMaxLineBytes) return ReadEnd::kTooLong;
    if (from_child_ < 0) return ReadEnd::kClosed;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return ReadEnd::kTimeout;
    pollfd p{from_child_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) return ReadEnd::kClosed;
    if (ready <= 0) continue;
    char chunk[4096];
    const ssize_t n = ::read(from_child_, chunk, sizeof(chunk));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Close(&from_child_);
      return ReadEnd::kClosed;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

std::string ChildProcess::ExitDescription(std::chrono::milliseconds wait) {
  const auto until = std::chrono::steady_clock::now() + wait;
  while (!status_) {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      status_ = status;
      break;
    }
    if (done < 0 || std::chrono::steady_clock::now() >= until) return "is still running";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // a signal by name: "11 (Segmentation fault)"
  const auto signal_text = [](int signal) {
    const char* name = ::strsignal(signal);
    return std::to_string(signal) + (name != nullptr ? std::string(" (") + name + ")" : "");
  };
  if (WIFEXITED(*status_)) {
    const int code = WEXITSTATUS(*status_);
    // the shell reports a command killed by signal N as status 128 + N
    const std::string shell = code > 128 && code < 128 + 32
                                  ? ", the shell's report of signal " + signal_text(code - 128)
                                  : "";
    return "exited with status " + std::to_string(code) + shell;
  }
  if (WIFSIGNALED(*status_)) return "was killed by signal " + signal_text(WTERMSIG(*status_));
  return "ended";
}

void ChildProcess::Kill() {
  if (pid_ <= 0) return;
  // the whole group: the shell's children too (an agent the shell started and still runs)
  ::kill(-pid_, SIGKILL);
  if (status_) return;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  status_ = status;
}

}  // namespace ecaif::agents
