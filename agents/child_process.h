#pragma once

// A child process that the harness talks to in lines of text over its stdin and stdout (POSIX
// pipes): the one stateful adapter under the process agent (agents/process_agent.h). Its stderr
// is the harness's. The child is `/bin/sh -c COMMAND` in the harness's working directory, in a
// process group of its own that is killed (SIGKILL) when this object is destroyed, so that
// nothing the command started outlives its agent. The shell is also killed (Linux) when the
// thread that started it ends; what the shell started then sees its input closed.

#include <sys/types.h>
#include <chrono>
#include <optional>
#include <string>

namespace ecaif::agents {

// Why ReadLine returned no line.
enum class ReadEnd {
  kLine,     // a line was read
  kTimeout,  // no complete line before the deadline
  kClosed,   // the child closed its stdout (it exited or crashed)
  kTooLong,  // the line grew past ChildProcess::kMaxLineBytes
};

// One child process with a line protocol. Not thread-safe; not copyable.
class ChildProcess {
 public:
  // The longest line ReadLine accepts, bytes (1 MiB).
  static constexpr std::size_t kMaxLineBytes = 1 << 20;

  // Starts `/bin/sh -c command`. Throws std::runtime_error when the pipes or the process cannot
  // be made (a command that does not exist still starts: the shell then exits with 127).
  // Ignores SIGPIPE in the whole process from then on, so that writing to a child that exited is
  // an error, not the harness's death.
  explicit ChildProcess(const std::string& command);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Writes `line` and a '\n' to the child's stdin. Returns false when the child no longer reads
  // it (its stdin is closed: it exited).
  bool WriteLine(const std::string& line);

  // Reads the next line of the child's stdout (without its '\n') into `*line`, waiting until
  // `deadline` at most.
  ReadEnd ReadLine(std::chrono::steady_clock::time_point deadline, std::string* line);

  // Returns how the child ended ("exited with status 3", "was killed by signal 11
  // (Segmentation fault)"), waiting up to `wait` for it to end; "is still running" when it has
  // not.
  std::string ExitDescription(std::chrono::milliseconds wait);

  // The child's process id.
  pid_t pid() const { return pid_; }

 private:
  // kills the child (SIGKILL) unless it has ended, and reaps it
  void Kill();

  pid_t pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  // bytes read past the last complete line
  std::string buffer_;
  // the wait status once the child has been reaped
  std::optional<int> status_;
};

}  // namespace ecaif::agents
