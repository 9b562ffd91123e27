// A tool run as a child process, its stdout and stderr on one pipe, for the
// link tools' tests: start, read its first line (the proxy's port), signal
// it, wait for its exit code and the rest of its output.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace link_test {

class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The next line of output, without its newline; "" if none came within the timeout.
  std::string ReadLine(std::chrono::milliseconds timeout);
  void Signal(int signal_number);
  // Waits for the exit (killing the child after the timeout) and reads the
  // rest of the output; the exit code, or -1 if it did not exit normally.
  int Wait(std::chrono::milliseconds timeout);
  const std::string& output() const { return output_; }  // everything read so far

 private:
  bool ReadSome(std::chrono::milliseconds timeout);

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
  std::size_t line_start_ = 0;
  bool exited_ = false;
  int exit_code_ = -1;
};

// Runs a tool to completion: exit code and everything it printed.
struct Outcome {
  int exit_code;
  std::string output;
};
Outcome RunTool(const std::string& program, const std::vector<std::string>& args);

}  // namespace link_test
