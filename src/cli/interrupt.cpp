#include "interrupt.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "annevo/files.h"

namespace annevo::cli {

namespace {

sigset_t watchedSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

InterruptHandler::InterruptHandler(OnSignal onSignal) : onSignal_(std::move(onSignal)) {
  const sigset_t set = watchedSignals();
  if (pthread_sigmask(SIG_BLOCK, &set, &previous_) != 0) throw std::runtime_error("pthread_sigmask failed");
  signalFd_ = ::signalfd(-1, &set, SFD_CLOEXEC);
  stopFd_ = ::eventfd(0, EFD_CLOEXEC);
  if (signalFd_ < 0 || stopFd_ < 0) {
    const std::string reason = std::strerror(errno);
    if (signalFd_ >= 0) ::close(signalFd_);
    if (stopFd_ >= 0) ::close(stopFd_);
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
    throw std::runtime_error("watching signals failed: " + reason);
  }
  watcher_ = std::thread([this] { watch(); });
}

InterruptHandler::~InterruptHandler() {
  const std::uint64_t one = 1;
  if (::write(stopFd_, &one, sizeof one) < 0) std::perror("annevo: stopping the signal watcher");
  watcher_.join();
  ::close(signalFd_);
  ::close(stopFd_);
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

void InterruptHandler::watch() {
  pollfd fds[2] = {{signalFd_, POLLIN, 0}, {stopFd_, POLLIN, 0}};
  for (;;) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0) return;  // the destructor
    signalfd_siginfo info{};
    if (::read(signalFd_, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) continue;
    const int signal = static_cast<int>(info.ssi_signo);
    annevo::atomicWriteLock().lock();  // kept: the process ends between atomic writes
    try {
      onSignal_(signal);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "annevo: while ending on signal %d: %s\n", signal, e.what());
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(128 + signal);
  }
}

}  // namespace annevo::cli
