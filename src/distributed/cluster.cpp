// The processes of a command (include/distributed/cluster.h).
#include "distributed/cluster.h"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <stdexcept>

#ifdef ANNEVO_HAVE_MPI
#include <mpi.h>
#endif

namespace distributed {

namespace {

// Environment variables an MPI launcher sets for the processes it starts
// (Open MPI's mpirun, PMIx as srun --mpi=pmix sets it, MPICH's Hydra and
// PMI-1/2).
bool startedByLauncher() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(var)) return true;
  return false;
}

const char kStoppedMessage[] =
    "annevo: the MPI job was stopped before its end (a rank died, or the job was cancelled): its outputs are "
    "incomplete (no Markdown table; a --json file says \"complete\": false and can be continued with --resume)\n";

// Rank 0 stopped from outside (cluster.h, 5): only async-signal-safe calls.
void stoppedHandler(int sig) {
  const ssize_t ignored = ::write(STDERR_FILENO, kStoppedMessage, sizeof kStoppedMessage - 1);
  (void)ignored;
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

const char* stoppedMessage() { return kStoppedMessage; }

bool mpiBuilt() {
#ifdef ANNEVO_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void Backoff::wait() {
  const timespec t{0, micros_ * 1000};
  ::nanosleep(&t, nullptr);
  micros_ = micros_ * 2 > 200 ? 200 : micros_ * 2;
}

Cluster& Cluster::current() {
  static Cluster cluster;
  return cluster;
}

Cluster& Cluster::join(int& argc, char**& argv) {
  Cluster& c = current();
#ifdef ANNEVO_HAVE_MPI
  if (c.joined_ || !startedByLauncher()) return c;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
  c.joined_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  if (c.distributed() && c.root()) {
    ::signal(SIGTERM, stoppedHandler);
    ::signal(SIGINT, stoppedHandler);
  }
#else
  (void)argc;
  (void)argv;
  (void)startedByLauncher;
  (void)stoppedHandler;
#endif
  return c;
}

void Cluster::send(int to, int tag, const std::string& bytes) {
#ifdef ANNEVO_HAVE_MPI
  if (!distributed()) throw std::logic_error("Cluster::send: not an MPI job");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
#else
  (void)to, (void)tag, (void)bytes;
  throw std::logic_error("Cluster::send: built without MPI");
#endif
}

std::optional<Message> Cluster::poll() {
#ifdef ANNEVO_HAVE_MPI
  if (!distributed()) throw std::logic_error("Cluster::poll: not an MPI job");
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
#else
  throw std::logic_error("Cluster::poll: built without MPI");
#endif
}

Message Cluster::receive() {
  Backoff backoff;
  for (;;) {
    if (std::optional<Message> m = poll()) return std::move(*m);
    backoff.wait();
  }
}

int Cluster::leave(int exitCode) {
#ifdef ANNEVO_HAVE_MPI
  if (joined_ && exitCode == 0) {
    MPI_Finalize();
    joined_ = false;
  }
#endif
  return exitCode;
}

}  // namespace distributed
