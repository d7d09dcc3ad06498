// ann::detail::layoutAndRender with Graphviz's layout library (libgvc): the
// pictures (png, svg) and laid-out .dot files of NNOutput. A separate object
// of the rtnn target, so a program that reads and writes only .dot files (the
// robot build, annevo-robot) links libcgraph alone (docs/real-robot.md).
//
// Graphviz's dot layout is not safe on unbounded input: chains of 3·10^4+
// nodes crash it (cluster marking) and dense graphs take minutes. So
//   1. a network above kMaxLayoutNeurons neurons or kMaxLayoutLinks links is
//      refused with a message saying so (docs/dot-format.md, "Pictures");
//   2. the layout and rendering run in a forked child process with a CPU-time
//      limit (kLayoutCpuSeconds), an address-space limit (kLayoutBytes) and a
//      wall-clock deadline (kLayoutWallSeconds); the child sends the rendered
//      bytes through a pipe;
//   3. the parent turns a crash, a limit or a Graphviz error of the child into
//      an annevo::UserError; the calling process is never taken down.
#include <fcntl.h>
#include <graphviz/gvc.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "annevo/error.h"

namespace ann::detail {

namespace {

constexpr int kMaxLayoutNeurons = 5000;
constexpr int kMaxLayoutLinks = 20000;
constexpr rlim_t kLayoutCpuSeconds = 15;
constexpr int kLayoutWallSeconds = 40;
constexpr rlim_t kLayoutBytes = rlim_t(4) << 30;  // 4 GiB of address space

// The one gvc context of the process (called with dot_common.h's Graphviz lock
// held). It is never freed on purpose: Graphviz 2.43's pango text plugin keeps
// a static pointer to a font name owned by the context that measured it last,
// so freeing a context and laying out with a fresh one reads freed memory
// (found with ASan). The context stays reachable, so leak checkers do not
// count it.
GVC_t* sharedContext() {
  static GVC_t* gvc = gvContext();
  return gvc;
}

struct RenderDataDeleter {
  void operator()(char* data) const { gvFreeRenderData(data); }
};

// Frees a layout (gvFreeLayout) before the graph closes.
class LayoutGuard {
 public:
  LayoutGuard(GVC_t* gvc, Agraph_t* g) : gvc_(gvc), g_(g) {}
  ~LayoutGuard() { gvFreeLayout(gvc_, g_); }
  LayoutGuard(const LayoutGuard&) = delete;
  LayoutGuard& operator=(const LayoutGuard&) = delete;

 private:
  GVC_t* gvc_;
  Agraph_t* g_;
};

// Layout and rendering in this process (the child's work).
std::string renderHere(Agraph_t* g, const std::string& format, const std::function<std::string()>& messages) {
  GVC_t* gvc = sharedContext();
  if (gvc == nullptr) throw std::runtime_error("Graphviz: cannot create a gvc context");
  if (gvLayout(gvc, g, "dot") != 0) throw std::runtime_error("Graphviz dot layout failed: " + messages());
  LayoutGuard layoutGuard(gvc, g);
  char* data = nullptr;
  unsigned int length = 0;
  const int rc = gvRenderData(gvc, g, format.c_str(), &data, &length);
  const std::unique_ptr<char, RenderDataDeleter> owned(data);
  if (rc != 0) throw std::runtime_error("Graphviz cannot render " + format + ": " + messages());
  return std::string(data, length);
}

bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void childMain(int fd, Agraph_t* g, const std::string& format,
                            const std::function<std::string()>& messages) {
  rlimit cpu{kLayoutCpuSeconds, kLayoutCpuSeconds + 1};
  setrlimit(RLIMIT_CPU, &cpu);
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer reserves terabytes of address space
  rlimit as{kLayoutBytes, kLayoutBytes};
  setrlimit(RLIMIT_AS, &as);
#endif
  std::string reply;
  int status = 0;
  try {
    reply = "O" + renderHere(g, format, messages);
  } catch (const std::bad_alloc&) {
    reply = "Eran out of memory (limit " + std::to_string(kLayoutBytes >> 30) + " GiB)";
    status = 1;
  } catch (const std::exception& e) {
    reply = std::string("E") + e.what();
    status = 1;
  }
  _exit(writeAll(fd, reply.data(), reply.size()) ? status : 2);
}

std::string sizeText(Agraph_t* g) {
  return std::to_string(agnnodes(g)) + " neurons, " + std::to_string(agnedges(g)) + " links";
}

}  // namespace

std::string layoutAndRender(Agraph_t* g, const std::string& format, const std::function<std::string()>& messages) {
  // 1. The caps.
  if (agnnodes(g) > kMaxLayoutNeurons || agnedges(g) > kMaxLayoutLinks)
    throw annevo::UserError("the network is too large to draw (" + sizeText(g) + "); pictures and laid-out .dot " +
                            "files are made for at most " + std::to_string(kMaxLayoutNeurons) + " neurons and " +
                            std::to_string(kMaxLayoutLinks) +
                            " links (Graphviz's dot layout crashes or runs for minutes beyond); write a .dot "
                            "file without layout instead (annevo net prune -o NET.dot)");
  // 2. The child (buffered output flushed first, so it is not written twice).
  std::fflush(nullptr);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t child = fork();
  if (child < 0) {
    const int err = errno;
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("fork for the Graphviz layout: ") + std::strerror(err));
  }
  if (child == 0) {
    close(fds[0]);
    childMain(fds[1], g, format, messages);
  }
  close(fds[1]);
  // 3. The parent reads until the child closes the pipe or the deadline.
  std::string reply;
  bool late = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kLayoutWallSeconds);
  char buf[65536];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      late = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      late = ready == 0;
      break;
    }
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    reply.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  if (late) kill(child, SIGKILL);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string what = "Graphviz's dot layout of this network (" + sizeText(g) + ") ";
  if (late)
    throw annevo::UserError(what + "took more than " + std::to_string(kLayoutWallSeconds) + " s and was stopped");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || sig == SIGKILL)
      throw annevo::UserError(what + "used more than " + std::to_string(kLayoutCpuSeconds) +
                              " s of CPU time and was stopped");
    throw annevo::UserError(what + "crashed (" + strsignal(sig) + "); no picture was written");
  }
  if (!reply.empty() && reply[0] == 'O' && WIFEXITED(status) && WEXITSTATUS(status) == 0) return reply.substr(1);
  if (!reply.empty() && reply[0] == 'E') throw annevo::UserError(what + "failed: " + reply.substr(1));
  throw annevo::UserError(what + "failed (the layout process exited with status " +
                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                          "; Graphviz exits this way when it runs out of memory, here at most " +
                          std::to_string(kLayoutBytes >> 30) + " GiB)");
}

}  // namespace ann::detail
