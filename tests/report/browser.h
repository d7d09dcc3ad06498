// A headless Chromium driven over the DevTools protocol for the report's
// browser tests (ctest label "browser"). Debian's `chromium` is started with
// --remote-debugging-pipe: commands go to its fd 3 and answers and events
// come from its fd 4, NUL-terminated JSON, so no network port or WebSocket
// is involved. One page; console messages, exceptions and log entries of
// level error are collected from the start.
#pragma once

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace browsertest {

class Browser {
 public:
  // Starts chromium with a fresh profile under `workDir` and opens a blank
  // page of width x height CSS pixels. Throws std::runtime_error when
  // chromium is missing or does not answer.
  Browser(const std::string& workDir, int width, int height);
  ~Browser();
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  // Loads `url` and waits for its load event.
  void open(const std::string& url);
  // Runtime.evaluate with returnByValue; an exception in the page throws.
  nlohmann::json evaluate(const std::string& expression);
  // Evaluates `expression` until it is true or `timeout` passes.
  bool waitFor(const std::string& expression, std::chrono::milliseconds timeout);
  // PNG bytes of the page, or of the CSS-pixel rectangle (x, y, w, h) of the
  // whole document (beyond the viewport too).
  std::string screenshot();
  std::string screenshot(double x, double y, double w, double h);

  // Console errors, uncaught exceptions and log entries of level error, as text.
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  nlohmann::json call(const std::string& method, nlohmann::json params = nlohmann::json::object(), bool session = true);
  nlohmann::json readMessage(std::chrono::steady_clock::time_point deadline);
  void handleEvent(const nlohmann::json& event);

  int pid_ = -1;
  int toBrowser_ = -1, fromBrowser_ = -1;
  std::string buffer_, session_;
  std::uint64_t nextId_ = 1;
  std::vector<std::string> errors_;
  bool loaded_ = false;
};

// Decodes base64 text.
std::string base64Decode(const std::string& text);

// What a screenshot shows: its size, how many distinct colours, and the
// fraction of pixels that differ from the most common colour.
struct PictureStats {
  int width = 0, height = 0;
  std::size_t colours = 0;
  double notBackground = 0.0;
};
PictureStats analysePng(const std::string& png);

}  // namespace browsertest
