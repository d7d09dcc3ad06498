// distributed::Cluster — the processes one command runs on: this process
// alone, or the ranks of an MPI job (docs/cluster.md).
//
//  1. join() at the start of main(): when an MPI launcher (mpirun, or srun
//     with PMIx) started the process (its environment says so) and the build
//     has MPI, the process joins the job (MPI_Init_thread, FUNNELED: only the
//     main thread talks to the other ranks). Otherwise, and in a build
//     without MPI, the cluster is this process alone (size 1) and nothing
//     of MPI is touched: everything works as without it.
//  2. Rank 0 (root) alone prints and writes outputs; the other ranks
//     (workers) do what it sends them (distributed/dispatch.h).
//  3. Messages are byte strings with a tag, sent to one rank; waiting for
//     one polls with short sleeps (from 10 us up to 200 us), so a waiting
//     rank leaves its core to the ranks that compute (MPI's blocking receive
//     would spin on it).
//  4. leave(exitCode) at the end of main(): MPI_Finalize after success. After
//     a failure a rank exits without it, and the launcher ends the whole job
//     (a rank that ends with an error, or dies, fails the job).
//  5. On rank 0 of a job, SIGTERM and SIGINT (the launcher stopping the job,
//     e.g. because another rank died) print that the job was stopped and that
//     its outputs are incomplete, then end the process.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace distributed {

// True if this build can join MPI jobs.
bool mpiBuilt();

// What rank 0 prints when the MPI job is stopped from outside (a rank died,
// or the job was cancelled): its outputs are incomplete and how to go on.
const char* stoppedMessage();

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

class Cluster {
 public:
  // Joins the MPI job when an MPI launcher started this process (once, at the
  // start of main; later calls return the same cluster).
  static Cluster& join(int& argc, char**& argv);
  // The cluster join() made (this process alone if join() was not called).
  static Cluster& current();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  // Sends `bytes` with `tag` to rank `to` (distributed() only).
  void send(int to, int tag, const std::string& bytes);
  // A message from any rank if one has arrived, else nothing (does not wait).
  std::optional<Message> poll();
  // Waits for the next message from any rank.
  Message receive();

  // The end of main(): returns exitCode (see 4 above).
  int leave(int exitCode);

  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

 private:
  Cluster() = default;
  int rank_ = 0;
  int size_ = 1;
  bool joined_ = false;  // MPI_Init was called
};

// Sleeps of a waiting loop: 10 us, doubling up to 200 us; reset() after work.
class Backoff {
 public:
  void wait();
  void reset() { micros_ = 10; }

 private:
  long micros_ = 10;
};

}  // namespace distributed
