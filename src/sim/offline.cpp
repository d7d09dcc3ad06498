// Offline evolution in the simulator host (offline.h).
#include "offline.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include "annevo/error.h"
#include "distributed/dispatch.h"
#include "sim/controller.h"

namespace sim {

namespace {

// An evaluation as bytes (pipes and MPI): the world's seed (8 bytes), the
// controller's name (4-byte length, text), the network's .dot text.
std::string encodeTask(const std::string& controller, const OfflineEvolution::Evaluation& e) {
  std::string out(12, '\0');
  const auto size = static_cast<std::uint32_t>(controller.size());
  std::memcpy(out.data(), &e.worldSeed, 8);
  std::memcpy(out.data() + 8, &size, 4);
  return out + controller + e.network;
}

std::pair<std::string, OfflineEvolution::Evaluation> decodeTask(const std::string& bytes) {
  std::uint32_t size = 0;
  OfflineEvolution::Evaluation e;
  if (bytes.size() < 12)
    throw std::runtime_error("an offline evaluation of " + std::to_string(bytes.size()) + " bytes");
  std::memcpy(&e.worldSeed, bytes.data(), 8);
  std::memcpy(&size, bytes.data() + 8, 4);
  if (bytes.size() < 12 + std::size_t{size})
    throw std::runtime_error("an offline evaluation cut inside its controller name");
  e.network = bytes.substr(12 + std::size_t{size});
  return {bytes.substr(12, size), std::move(e)};
}

std::string encodeScore(double score) {
  std::string out(8, '\0');
  std::memcpy(out.data(), &score, 8);
  return out;
}

double decodeScore(const std::string& bytes) {
  if (bytes.size() != 8) throw std::runtime_error("a score of " + std::to_string(bytes.size()) + " bytes");
  double score = 0;
  std::memcpy(&score, bytes.data(), 8);
  return score;
}

// --- worker processes --------------------------------------------------------
// A frame on a socket pair: tag (1 byte: 'T' task, 'R' result, 'E' error
// message), length (8 bytes), bytes.

bool readAll(int fd, char* data, std::size_t size) {  // false: end of file before the first byte
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("offline worker socket: ") + std::strerror(errno));
    if (n == 0) {
      if (done == 0) return false;
      throw std::runtime_error("offline worker socket: a message cut short");
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void writeAll(int fd, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::send(fd, data + done, size - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(std::string("offline worker socket: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

void writeFrame(int fd, char tag, const std::string& bytes) {
  char head[9];
  head[0] = tag;
  const std::uint64_t size = bytes.size();
  std::memcpy(head + 1, &size, 8);
  writeAll(fd, head, sizeof head);
  writeAll(fd, bytes.data(), bytes.size());
}

std::optional<std::pair<char, std::string>> readFrame(int fd) {
  char head[9];
  if (!readAll(fd, head, sizeof head)) return std::nullopt;
  std::uint64_t size = 0;
  std::memcpy(&size, head + 1, 8);
  if (size > (std::uint64_t{1} << 32))
    throw std::runtime_error("offline worker socket: a message of " + std::to_string(size) + " bytes");
  std::string bytes(size, '\0');
  if (size > 0 && !readAll(fd, bytes.data(), bytes.size()))
    throw std::runtime_error("offline worker socket: a message cut short");
  return std::make_pair(head[0], std::move(bytes));
}

// A worker process: evaluates what comes until its socket closes.
[[noreturn]] void workerLoop(int fd, const distributed::Work& work) {
  std::signal(SIGINT, SIG_IGN);  // the host decides when the run ends
  std::signal(SIGTERM, SIG_IGN);
  try {
    while (const auto frame = readFrame(fd)) {
      try {
        writeFrame(fd, 'R', work(frame->second));
      } catch (const std::exception& e) {
        writeFrame(fd, 'E', e.what());
      }
    }
  } catch (...) {
    ::_exit(1);
  }
  ::_exit(0);
}

}  // namespace

WorkerPool::WorkerPool(unsigned count, const distributed::Work& work) {
  std::fflush(nullptr);
  for (unsigned w = 0; w < count; ++w) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
      throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int e = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("cannot start an offline worker process: ") + std::strerror(e));
    }
    if (pid == 0) {
      ::close(fds[0]);
      for (const Worker& other : workers_) ::close(other.fd);  // their ends stay the host's alone
      workerLoop(fds[1], work);
    }
    ::close(fds[1]);
    workers_.push_back(Worker{pid, fds[0], std::nullopt});
  }
}

WorkerPool::~WorkerPool() {
  for (Worker& w : workers_) {
    ::close(w.fd);
    if (w.busy && w.pid > 0) ::kill(w.pid, SIGKILL);  // an evaluation nobody waits for
  }
  for (Worker& w : workers_) {
    if (w.pid <= 0) continue;  // already waited for
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool WorkerPool::run(const std::vector<std::string>& tasks, std::vector<std::string>& answers,
                     const volatile std::sig_atomic_t& stop) {
  answers.assign(tasks.size(), {});
  std::size_t next = 0, done = 0;
  while (done < tasks.size()) {
    if (stop) return false;
    for (Worker& w : workers_)
      if (!w.busy && next < tasks.size()) {
        writeFrame(w.fd, 'T', tasks[next]);
        w.busy = next++;
      }
    std::vector<pollfd> fds;
    std::vector<Worker*> polled;
    for (Worker& w : workers_)
      if (w.busy) {
        fds.push_back(pollfd{w.fd, POLLIN, 0});
        polled.push_back(&w);
      }
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;  // a signal: look at `stop`
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (!fds[i].revents) continue;
      Worker& w = *polled[i];
      const auto frame = readFrame(w.fd);
      if (!frame) throw std::runtime_error(died(w));
      const std::size_t k = *w.busy;
      w.busy.reset();
      if (frame->first == 'E')
        throw std::runtime_error("offline worker process " + std::to_string(w.pid) + ": " + frame->second);
      answers[k] = frame->second;
      ++done;
    }
  }
  return true;
}

std::string WorkerPool::died(Worker& w) {
  int status = 0;
  pid_t r = 0;
  while ((r = ::waitpid(w.pid, &status, 0)) < 0 && errno == EINTR) {
  }
  w.busy.reset();
  std::string how = "ended";
  if (r == w.pid && WIFSIGNALED(status))
    how = "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  else if (r == w.pid && WIFEXITED(status))
    how = "exited with code " + std::to_string(WEXITSTATUS(status));
  w.pid = -1;  // waited for
  return "offline worker process " + how + " during an evaluation; the run is incomplete";
}

OfflineEvolution* offlineController(Simulation& world, std::string* name) {
  OfflineEvolution* found = nullptr;
  for (ControllerComponentBase* c : world.gameManager().controllers()) {
    auto* e = dynamic_cast<OfflineEvolution*>(c);
    if (!e || !e->offline()) continue;
    if (found)
      throw annevo::UserError("controllers '" + *name + "' and '" + c->controllerName() +
                                  "' both have mode=offline; expected at most one controller evolving offline",
                              world.scenario().file);
    found = e;
    *name = c->controllerName();
  }
  return found;
}

double evaluateOffline(const Scenario& scenario, const std::string& controllerName,
                       const OfflineEvolution::Evaluation& evaluation) {
  Simulation world(scenario, RunOptions{"", evaluation.worldSeed});
  auto* c = dynamic_cast<OfflineEvolution*>(world.gameManager().findController(controllerName));
  if (!c || !c->offline()) throw std::logic_error("evaluation world: no offline controller '" + controllerName + "'");
  c->evaluate(evaluation.network);
  world.run(c->evaluationTicks());
  const double score = c->score();
  world.finish();
  return score;
}

OfflineSummary runOffline(const Scenario& scenario, const std::string& controllerName, OfflineEvolution& controller,
                          unsigned workers, const volatile std::sig_atomic_t& stop,
                          const std::function<void(const OfflineSummary&)>& afterBatch) {
  distributed::Cluster& cluster = distributed::Cluster::current();
  if (cluster.distributed() && workers > 1)
    throw annevo::UserError("--workers " + std::to_string(workers) +
                            ": in an MPI job every rank evaluates one world at a time; expected no --workers (or 1)");
  const distributed::Work work = [&](const std::string& task) {
    const auto [name, evaluation] = decodeTask(task);
    return encodeScore(evaluateOffline(scenario, name, evaluation));
  };
  OfflineSummary summary;
  summary.evaluators = cluster.distributed() ? static_cast<unsigned>(cluster.size()) : workers;
  controller.begin();
  std::optional<WorkerPool> pool;
  if (!cluster.distributed() && workers > 1) pool.emplace(workers, work);
  for (;;) {
    if (stop) {
      summary.interrupted = true;
      return summary;
    }
    const std::vector<OfflineEvolution::Evaluation> batch = controller.nextBatch();
    if (batch.empty()) return summary;
    std::vector<std::string> tasks, answers(batch.size());
    for (const OfflineEvolution::Evaluation& e : batch) tasks.push_back(encodeTask(controllerName, e));
    if (pool) {
      if (!pool->run(tasks, answers, stop)) {
        summary.interrupted = true;
        return summary;
      }
    } else if (cluster.distributed()) {
      distributed::dispatch(
          cluster, tasks.size(), [&](std::size_t k) { return tasks[k]; }, work,
          [&](std::size_t k, const std::string& answer) { answers[k] = answer; });
    } else {
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        if (stop) {
          summary.interrupted = true;
          return summary;
        }
        answers[k] = work(tasks[k]);
      }
    }
    std::vector<double> scores;
    for (const std::string& a : answers) scores.push_back(decodeScore(a));
    controller.tell(scores);
    ++summary.batches;
    summary.worlds += batch.size();
    if (afterBatch) afterBatch(summary);
  }
}

int serveRank(const std::string& scenarioFile, const PluginTrust& trust) {
  std::optional<GetConfig> config;
  distributed::serve(distributed::Cluster::current(), [&](const std::string& task) {
    if (!config) {
      config.emplace();
      config->setPluginTrust(trust);
      config->parseFile(scenarioFile);
    }
    const auto [name, evaluation] = decodeTask(task);
    return encodeScore(evaluateOffline(config->scenario(), name, evaluation));
  });
  return 0;
}

}  // namespace sim
