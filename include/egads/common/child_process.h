// Running a piece of work in a child process, so that a library which ends
// the process (SUMO's assertions call abort()) loses only that piece.
//
//   std::string out = egads::RunInChild("town03", [&] { return Evaluate(...).dump(); });
//
// The child is a fork() of the caller: it sees the caller's memory as it was
// and returns its result as a string through a pipe. An egads::Error thrown
// in the child is thrown again in the caller with its type (IoError,
// ConfigError, SimError) and message; a child killed by a signal or ending
// without a result becomes a SimError that names the work and the signal.
//
// GNU OpenMP's thread pool does not survive fork(): the caller must not have
// run a parallel region before (egads eval forks before it loads an agent).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "egads/common/error.h"

namespace egads {

namespace child_detail {

inline bool WriteAll(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

inline std::string ReadAll(int fd) {
  std::string s;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    s.append(buf, static_cast<size_t>(n));
  }
  return s;
}

// The child's answer: one kind letter, then the text (result or message).
// r: result, i: IoError, c: ConfigError, s: SimError, e: any other error.
inline char KindOf(const std::exception& e) {
  if (dynamic_cast<const IoError*>(&e)) return 'i';
  if (dynamic_cast<const ConfigError*>(&e)) return 'c';
  if (dynamic_cast<const SimError*>(&e)) return 's';
  return 'e';
}

}  // namespace child_detail

inline std::string RunInChild(const std::string& what, const std::function<std::string()>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw SimError(what + ": could not create a pipe (" + std::strerror(errno) + ")");
  std::cout.flush();  // else the child's copy of the buffer is printed twice
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw SimError(what + ": could not start a child process (" + std::strerror(errno) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    // Die of a fatal signal, not through a handler the caller installed, so
    // that the caller can name it (SIGINT keeps its handler: stop requests).
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    std::string answer;
    try {
      const std::string result = work();
      answer.reserve(result.size() + 1);
      answer.push_back('r');
      answer += result;
    } catch (const std::exception& e) {
      answer.assign(1, child_detail::KindOf(e));
      answer += e.what();
    }
    std::cout.flush();
    std::cerr.flush();
    const bool sent = child_detail::WriteAll(fds[1], answer);
    ::close(fds[1]);
    // _exit: no static destructors or atexit handlers of the parent's state.
    ::_exit(sent ? 0 : 3);
  }
  ::close(fds[1]);
  const std::string answer = child_detail::ReadAll(fds[0]);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    throw SimError(what + ": the process was killed by signal " + std::to_string(sig) + " (SIG" +
                   (name ? name : "?") + ")" +
                   (sig == SIGABRT ? "; an assertion in the simulator ends it this way, see the lines above" : ""));
  }
  if (answer.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw SimError(what + ": the child process ended without a result (exit status " +
                   std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  const std::string text = answer.substr(1);
  switch (answer[0]) {
    case 'r': return text;
    case 'i': throw IoError(IoError::Message{}, text);
    case 'c': throw ConfigError(ConfigError::Message{}, text);
    case 's': throw SimError(text);
    default: throw Error(text);
  }
}

}  // namespace egads
