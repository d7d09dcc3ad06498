// annevo::cli::InterruptHandler — SIGINT, SIGTERM and SIGHUP for commands
// that write their results as they go (annevo benchmark and experiment).
//
// The constructor blocks the three signals in the calling thread (threads
// started later inherit the mask) and watches them on a thread of its own
// (signalfd). On one, that thread waits until no atomic write of the process
// is under way (annevo::atomicWriteLock()), keeps the lock, calls onSignal
// (e.g. the run manifest says "interrupted", a line says how to resume),
// and ends the process with exit code 128 + the signal, without unwinding
// the threads still computing. Files written atomically are whole or
// untouched; nothing else of the run is saved.
//
// The destructor stops watching and restores the signal mask; a signal
// that arrived meanwhile then takes its default action.
#pragma once

#include <signal.h>

#include <functional>
#include <thread>

namespace annevo::cli {

class InterruptHandler {
 public:
  using OnSignal = std::function<void(int signal)>;
  explicit InterruptHandler(OnSignal onSignal);
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  void watch();

  OnSignal onSignal_;
  sigset_t previous_{};
  int signalFd_ = -1, stopFd_ = -1;
  std::thread watcher_;
};

}  // namespace annevo::cli
