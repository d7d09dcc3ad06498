// Items of work over the ranks (include/distributed/dispatch.h).
#include "distributed/dispatch.h"

#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

namespace distributed {

void dispatch(Cluster& cluster, std::size_t count, const std::function<std::string(std::size_t)>& task,
              const Work& work, const std::function<void(std::size_t, const std::string&)>& accept) {
  struct Done {
    std::size_t k = 0;
    std::string answer;
    std::exception_ptr error;
  };
  std::mutex mutex;  // guards next, handOut, done, localRunning
  std::size_t next = 0;
  bool handOut = true;  // false after an error: no new items
  std::deque<Done> done;
  bool localRunning = true;
  auto take = [&]() -> std::optional<std::size_t> {
    std::lock_guard lock(mutex);
    if (!handOut || next >= count) return std::nullopt;
    return next++;
  };

  std::exception_ptr firstError;
  auto fail = [&](std::exception_ptr e) {
    if (!firstError) firstError = e;
    std::lock_guard lock(mutex);
    handOut = false;
  };
  auto acceptOne = [&](std::size_t k, const std::string& answer) {
    try {
      accept(k, answer);
    } catch (...) {
      fail(std::current_exception());
    }
  };

  std::vector<std::optional<std::size_t>> busy(static_cast<std::size_t>(cluster.size()));  // item of each worker
  std::size_t inFlight = 0;
  auto handTo = [&](int w) {
    if (const std::optional<std::size_t> k = take()) {
      cluster.send(w, kTask, task(*k));
      busy[static_cast<std::size_t>(w)] = *k;
      ++inFlight;
    }
  };
  for (int w = 1; w < cluster.size(); ++w) handTo(w);

  std::thread local([&] {
    for (std::optional<std::size_t> k = take(); k; k = take()) {
      Done d{*k, {}, nullptr};
      try {
        d.answer = work(task(*k));
      } catch (...) {
        d.error = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done.push_back(std::move(d));
    }
    std::lock_guard lock(mutex);
    localRunning = false;
  });
  // Stops the item thread and waits for it, whatever ends the loop below.
  struct Joiner {
    std::thread& thread;
    std::mutex& mutex;
    bool& handOut;
    ~Joiner() {
      {
        std::lock_guard lock(mutex);
        handOut = false;
      }
      thread.join();
    }
  } joiner{local, mutex, handOut};

  Backoff backoff;
  for (;;) {
    std::deque<Done> mine;
    bool running = false;
    {
      std::lock_guard lock(mutex);
      mine.swap(done);
      running = localRunning;
    }
    bool worked = !mine.empty();
    for (Done& d : mine) {
      if (d.error)
        fail(d.error);
      else
        acceptOne(d.k, d.answer);
    }
    if (inFlight > 0) {
      if (std::optional<Message> m = cluster.poll()) {
        worked = true;
        const auto w = static_cast<std::size_t>(m->source);
        if (w >= busy.size() || !busy[w])
          throw std::logic_error("a message from rank " + std::to_string(w) + ", which has no item");
        const std::size_t k = *busy[w];
        busy[w].reset();
        --inFlight;
        if (m->tag == kResult)
          acceptOne(k, m->bytes);
        else
          fail(std::make_exception_ptr(std::runtime_error("rank " + std::to_string(w) + ": " + m->bytes)));
        handTo(static_cast<int>(w));
      }
    }
    if (!running && inFlight == 0) break;  // `mine` held the thread's last answers
    if (worked)
      backoff.reset();
    else
      backoff.wait();
  }
  if (firstError) std::rethrow_exception(firstError);
}

void serve(Cluster& cluster, const Work& work) {
  for (;;) {
    const Message m = cluster.receive();
    if (m.tag == kStop) return;
    if (m.tag != kTask) throw std::logic_error("unexpected message " + std::to_string(m.tag) + " from rank 0");
    std::string reply;
    int tag = kResult;
    try {
      reply = work(m.bytes);
    } catch (const std::exception& e) {
      tag = kError;
      reply = e.what();
    }
    cluster.send(0, tag, reply);
  }
}

void stopWorkers(Cluster& cluster) {
  for (int w = 1; w < cluster.size(); ++w) cluster.send(w, kStop, {});
}

}  // namespace distributed
