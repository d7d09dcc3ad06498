// browsertest::Browser (browser.h): Chromium over --remote-debugging-pipe.
#include "browser.h"

#include <fcntl.h>
#include <png.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>
#include <unordered_map>

namespace browsertest {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr auto kCallTimeout = std::chrono::seconds(60);

}  // namespace

Browser::Browser(const std::string& workDir, int width, int height) {
  if (::access(kChromium, X_OK) != 0)
    throw std::runtime_error(std::string(kChromium) + " is missing: install Debian's chromium (scripts/setup.sh)");
  const std::string profile = workDir + "/chromium-profile";
  std::filesystem::remove_all(profile);
  std::filesystem::create_directories(profile);
  int commands[2], answers[2];
  if (::pipe(commands) != 0 || ::pipe(answers) != 0) throw std::runtime_error("pipe failed");
  const std::string log = workDir + "/chromium.log";
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // The child: its own process group (so the whole browser can be ended),
    // the protocol on fds 3 and 4, its output into chromium.log.
    ::setpgid(0, 0);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    const int r = ::dup(commands[0]), w = ::dup(answers[1]);
    ::dup2(r, 3);
    ::dup2(w, 4);
    for (int fd = 5; fd < 256; ++fd) ::close(fd);
    const std::string userData = "--user-data-dir=" + profile;
    const std::string size = "--window-size=" + std::to_string(width) + "," + std::to_string(height);
    const char* argv[] = {kChromium,
                          "--headless",
                          "--no-sandbox",
                          "--disable-gpu",
                          "--disable-quic",
                          "--no-first-run",
                          "--disable-background-networking",
                          "--disable-component-update",
                          "--disable-sync",
                          "--disable-extensions",
                          "--hide-scrollbars",
                          "--mute-audio",
                          "--remote-debugging-pipe",
                          userData.c_str(),
                          size.c_str(),
                          "about:blank",
                          nullptr};
    ::execv(kChromium, const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::close(commands[0]);
  ::close(answers[1]);
  toBrowser_ = commands[1];
  fromBrowser_ = answers[0];
  // The page: a new target, attached with a flat session.
  const json target = call("Target.createTarget", {{"url", "about:blank"}}, false);
  const json attached = call("Target.attachToTarget", {{"targetId", target.at("targetId")}, {"flatten", true}}, false);
  session_ = attached.at("sessionId");
  call("Runtime.enable");
  call("Log.enable");
  call("Page.enable");
  call("Emulation.setDeviceMetricsOverride",
       {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
}

Browser::~Browser() {
  if (pid_ > 0) {
    try {
      json close = {{"id", nextId_++}, {"method", "Browser.close"}};
      const std::string text = close.dump() + '\0';
      [[maybe_unused]] ssize_t n = ::write(toBrowser_, text.data(), text.size());
    } catch (...) {
    }
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        ::kill(-pid_, SIGKILL);  // the browser's own process group, started above
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  if (toBrowser_ >= 0) ::close(toBrowser_);
  if (fromBrowser_ >= 0) ::close(fromBrowser_);
}

json Browser::readMessage(Clock::time_point deadline) {
  while (true) {
    if (const auto end = buffer_.find('\0'); end != std::string::npos) {
      json message = json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      return message;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) throw std::runtime_error("chromium did not answer in time");
    pollfd p{fromBrowser_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::read(fromBrowser_, chunk, sizeof chunk);
    if (n <= 0) throw std::runtime_error("chromium closed the DevTools pipe");
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void Browser::handleEvent(const json& event) {
  const std::string method = event.value("method", "");
  const json& params = event.contains("params") ? event["params"] : json::object();
  if (method == "Page.loadEventFired") loaded_ = true;
  if (method == "Runtime.exceptionThrown") {
    const json& d = params.value("exceptionDetails", json::object());
    errors_.push_back("exception: " + d.value("text", std::string()) + " " +
                      (d.contains("exception") ? d["exception"].value("description", std::string()) : std::string()));
  }
  if (method == "Runtime.consoleAPICalled") {
    const std::string type = params.value("type", "");
    if (type == "error" || type == "assert") {
      std::string text = "console." + type + ":";
      for (const json& a : params.value("args", json::array()))
        text += " " + (a.contains("value") ? a["value"].dump() : a.value("description", std::string()));
      errors_.push_back(text);
    }
  }
  if (method == "Log.entryAdded") {
    const json& entry = params.value("entry", json::object());
    if (entry.value("level", "") == "error")
      errors_.push_back("log: " + entry.value("text", std::string()) + " " + entry.value("url", std::string()));
  }
}

json Browser::call(const std::string& method, json params, bool session) {
  const std::uint64_t id = nextId_++;
  json message = {{"id", id}, {"method", method}, {"params", std::move(params)}};
  if (session) message["sessionId"] = session_;
  const std::string text = message.dump() + '\0';
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(toBrowser_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot write to chromium");
    done += static_cast<std::size_t>(n);
  }
  const auto deadline = Clock::now() + kCallTimeout;
  while (true) {
    const json answer = readMessage(deadline);
    if (!answer.contains("id")) {
      handleEvent(answer);
      continue;
    }
    if (answer["id"] != id) continue;
    if (answer.contains("error")) throw std::runtime_error(method + ": " + answer["error"].dump());
    return answer.value("result", json::object());
  }
}

void Browser::open(const std::string& url) {
  loaded_ = false;
  call("Page.navigate", {{"url", url}});
  const auto deadline = Clock::now() + kCallTimeout;
  while (!loaded_) handleEvent(readMessage(deadline));
}

json Browser::evaluate(const std::string& expression) {
  const json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
  if (r.contains("exceptionDetails")) throw std::runtime_error("page exception: " + r["exceptionDetails"].dump());
  return r.at("result").value("value", json());
}

bool Browser::waitFor(const std::string& expression, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (evaluate("Boolean(" + expression + ")") == true) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

std::string Browser::screenshot() {
  const json metrics = call("Page.getLayoutMetrics");
  const json& size = metrics.at("cssContentSize");
  return screenshot(0, 0, size.at("width").get<double>(), size.at("height").get<double>());
}

std::string Browser::screenshot(double x, double y, double w, double h) {
  const json r =
      call("Page.captureScreenshot", {{"format", "png"},
                                      {"captureBeyondViewport", true},
                                      {"clip", {{"x", x}, {"y", y}, {"width", w}, {"height", h}, {"scale", 1}}}});
  return base64Decode(r.at("data").get<std::string>());
}

std::string base64Decode(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto at = alphabet.find(c);
    if (at == std::string::npos) continue;
    bits = (bits << 6) | static_cast<unsigned>(at);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xff);
    }
  }
  return out;
}

PictureStats analysePng(const std::string& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, png.data(), png.size()))
    throw std::runtime_error(std::string("not a PNG: ") + image.message);
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr))
    throw std::runtime_error(std::string("cannot decode the PNG: ") + image.message);
  PictureStats s;
  s.width = static_cast<int>(image.width);
  s.height = static_cast<int>(image.height);
  std::unordered_map<std::uint32_t, std::size_t> counts;
  for (std::size_t i = 0; i + 2 < pixels.size(); i += 3)
    ++counts[(std::uint32_t(pixels[i]) << 16) | (std::uint32_t(pixels[i + 1]) << 8) | pixels[i + 2]];
  std::size_t most = 0;
  for (const auto& [colour, n] : counts) most = std::max(most, n);
  const std::size_t total = pixels.size() / 3;
  s.colours = counts.size();
  s.notBackground = total ? 1.0 - static_cast<double>(most) / static_cast<double>(total) : 0.0;
  return s;
}

}  // namespace browsertest
