// Shared by the .dot reader (nn_read.cpp), the writer (nn_write.cpp) and the
// renderer (nn_render.cpp): cgraph and gvc keep global state, so one recursive
// mutex guards every call into them, and a MessageCapture collects what they
// report instead of letting it reach stderr.
#pragma once

#include <graphviz/cgraph.h>

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace ann {

namespace detail {
// Lays `g` out with dot and renders it as `format` (png, svg, dot); messages()
// is what Graphviz reported. nn_render.cpp defines it with libgvc; the weak
// definition in nn_write.cpp (no pictures) is what a program without libgvc
// gets.
std::string layoutAndRender(Agraph_t* g, const std::string& format, const std::function<std::string()>& messages);
}  // namespace detail

namespace dot {

// The lock held around every cgraph/gvc call.
std::recursive_mutex& graphvizMutex();

// While alive (with the lock held): Graphviz's warnings and errors go to
// `messages` instead of stderr, and cgraph's error counter starts from zero.
// Restores both after.
class MessageCapture {
 public:
  MessageCapture();
  ~MessageCapture();
  MessageCapture(const MessageCapture&) = delete;
  MessageCapture& operator=(const MessageCapture&) = delete;

  std::string messages;

 private:
  agusererrf previousFunction_ = nullptr;
  agerrlevel_t previousLevel_ = AGWARN;
};

// cgraph's API predates const.
inline char* cstr(const char* s) { return const_cast<char*>(s); }

// Control characters in text quoted back to the user become \xNN; at most
// `limit` bytes, then "...".
std::string printable(std::string_view text, std::size_t limit = 120);

}  // namespace dot
}  // namespace ann
