// ann::detail::layoutAndRender with Graphviz's layout library (libgvc): the
// pictures (png, svg) and laid-out .dot files of NNOutput. A separate object
// of the rtnn target, so a program that reads and writes only .dot files (the
// robot build, annevo-robot) links libcgraph alone (docs/real-robot.md).
#include <graphviz/gvc.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace ann::detail {

namespace {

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

}  // namespace

std::string layoutAndRender(Agraph_t* g, const std::string& format, const std::function<std::string()>& messages) {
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

}  // namespace ann::detail
