#include "coop/io/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "coop/io/interrupt.hpp"

extern char** environ;

namespace coop::io {

namespace {

/// A pipe whose ends close themselves.
struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (pipe2(fd, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  ~Pipe() {
    closeEnd(0);
    closeEnd(1);
  }
  void closeEnd(int i) {
    if (fd[i] >= 0) ::close(fd[i]);
    fd[i] = -1;
  }
};

/// The caller's environment with `extra` (NAME=value) added or replacing entries of that NAME.
std::vector<std::string> childEnvironment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& x : extra) replaced = replaced || x.substr(0, x.find('=')) == name;
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

/// Stops the child: SIGTERM, then SIGKILL after two seconds; reaps it.
void stopChild(pid_t pid) {
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 200; ++i) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace

ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty() || argv[0].empty()) throw std::invalid_argument("runProcess: no program");
  std::vector<std::string> args = argv;
  std::vector<std::string> env = childEnvironment(options.environment);
  std::vector<char*> arg_pointers = pointers(args);
  std::vector<char*> env_pointers = pointers(env);
  const char* cwd = options.working_directory.empty() ? nullptr : options.working_directory.c_str();

  Pipe in, out, err, status;  // status: the errno of a failed chdir/exec (close-on-exec)
  // SIGPIPE (the child closed its stdin early) is blocked here and discarded afterwards.
  sigset_t pipe_set, previous;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &previous);

  const pid_t pid = ::fork();
  if (pid < 0) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(errno));
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    sigset_t none;
    sigemptyset(&none);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    pthread_sigmask(SIG_SETMASK, &none, nullptr);
    ::dup2(in.fd[0], STDIN_FILENO);
    ::dup2(out.fd[1], STDOUT_FILENO);
    ::dup2(err.fd[1], STDERR_FILENO);
    int failure = 0;
    if (cwd && ::chdir(cwd) != 0) failure = errno;
    if (failure == 0) {
      ::execvpe(arg_pointers[0], arg_pointers.data(), env_pointers.data());
      failure = errno;
    }
    [[maybe_unused]] const ssize_t ignored = ::write(status.fd[1], &failure, sizeof failure);
    ::_exit(127);
  }
  in.closeEnd(0);
  out.closeEnd(1);
  err.closeEnd(1);
  status.closeEnd(1);

  if (options.on_start) options.on_start(static_cast<int>(pid));
  ProcessResult result;
  std::size_t written = 0;
  if (options.input.empty()) in.closeEnd(1);
  bool interrupted = false;
  while (out.fd[0] >= 0 || err.fd[0] >= 0 || in.fd[1] >= 0) {
    if (options.stop_on_interrupt && interruptSignal() != 0) {
      interrupted = true;
      break;
    }
    pollfd fds[3];
    int count = 0;
    int* owners[3];
    for (int* fd : {&in.fd[1], &out.fd[0], &err.fd[0]}) {
      if (*fd < 0) continue;
      fds[count] = {*fd, static_cast<short>(fd == &in.fd[1] ? POLLOUT : POLLIN), 0};
      owners[count++] = fd;
    }
    const int ready = ::poll(fds, count, 100);
    if (ready < 0 && errno != EINTR) break;
    for (int i = 0; i < count && ready > 0; ++i) {
      if (fds[i].revents == 0) continue;
      if (owners[i] == &in.fd[1]) {
        const ssize_t n =
            ::write(in.fd[1], options.input.data() + written, options.input.size() - written);
        if (n > 0) written += static_cast<std::size_t>(n);
        if (n < 0 && errno != EINTR && errno != EAGAIN) written = options.input.size();
        if (written == options.input.size()) in.closeEnd(1);
      } else {
        char buffer[4096];
        const ssize_t n = ::read(*owners[i], buffer, sizeof buffer);
        if (n > 0)
          (owners[i] == &out.fd[0] ? result.out : result.err).append(buffer, n);
        else if (n == 0 || (errno != EINTR && errno != EAGAIN))
          ::close(*owners[i]), *owners[i] = -1;
      }
    }
  }
  in.closeEnd(1);
  if (interrupted) {
    stopChild(pid);
  } else {
    int wait_status = 0;
    while (::waitpid(pid, &wait_status, 0) < 0) {
      if (errno != EINTR) break;
    }
    if (WIFEXITED(wait_status)) result.exit_code = WEXITSTATUS(wait_status);
    if (WIFSIGNALED(wait_status)) result.term_signal = WTERMSIG(wait_status);
  }
  const timespec zero{0, 0};
  while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (interrupted)
    throw Interrupted(interruptSignal(), argv[0] + " stopped: " + signalName(interruptSignal()));
  int failure = 0;
  if (::read(status.fd[0], &failure, sizeof failure) == static_cast<ssize_t>(sizeof failure))
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(failure));
  return result;
}

}  // namespace coop::io
