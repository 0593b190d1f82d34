// Debian's chromium, headless, driven over the DevTools protocol (a WebSocket on 127.0.0.1) for
// the view's browser test: open a page, evaluate JavaScript in it, take a PNG screenshot. The
// browser runs in a process group of its own with a fresh profile folder, and the destructor
// ends the whole group.
#pragma once

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "tests/view/ws_client.hpp"

namespace gs::test {

/// Where Debian's chromium package puts the browser.
inline const char* const kChromium = "/usr/bin/chromium";

/// base64 (RFC 4648, with padding) to bytes.
inline std::string base64_decode(std::string_view in) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (char c : in) {
    const int v = value(c);
    if (v < 0) continue;  // padding, line breaks
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

class Chromium {
 public:
  /// Starts chromium headless with `flags` added to the project's usual ones; its output goes to
  /// `log`. Throws when it does not start or does not open its DevTools port within 20 s.
  Chromium(const std::string& profile_dir, const std::string& log, const std::vector<std::string>& flags) {
    if (::access(kChromium, X_OK) != 0)
      throw std::runtime_error(std::string(kChromium) + " is missing: scripts/setup/setup-deps.sh installs Debian's chromium");
    std::filesystem::remove_all(profile_dir);
    std::filesystem::create_directories(profile_dir);
    std::vector<std::string> args = {kChromium,
                                     "--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--disable-quic",
                                     "--no-first-run",
                                     "--disable-background-networking",
                                     "--disable-component-update",
                                     "--disable-sync",
                                     "--user-data-dir=" + profile_dir,
                                     "--remote-debugging-address=127.0.0.1",
                                     "--remote-debugging-port=0"};
    args.insert(args.end(), flags.begin(), flags.end());
    args.emplace_back("about:blank");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
    // the DevTools port and the browser's path: the two lines of DevToolsActivePort
    const auto file = std::filesystem::path(profile_dir) / "DevToolsActivePort";
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::string port_line, path_line;
    while (std::chrono::steady_clock::now() < end) {
      std::ifstream in(file);
      if (in && std::getline(in, port_line) && std::getline(in, path_line) && !path_line.empty()) break;
      port_line.clear();
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error("chromium exited at start (see " + log + ")");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (port_line.empty()) throw std::runtime_error("chromium opened no DevTools port within 20 s (see " + log + ")");
    browser_ = std::make_unique<WsClient>(static_cast<unsigned short>(std::stoi(port_line)), path_line);
    browser_->set_timeout(std::chrono::milliseconds(15000));
  }

  ~Chromium() {
    try {
      if (browser_) send("Browser.close", nlohmann::json::object(), false);
    } catch (...) {
      // it may be gone already
    }
    browser_.reset();
    if (pid_ <= 0) return;
    // a moment to close by itself, then the whole process group
    for (int i = 0; i < 40; ++i) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (pid_ > 0) {
      ::kill(-pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  /// Opens `url` in a new page of `width` x `height` CSS pixels and attaches to it.
  void open(const std::string& url, int width, int height) {
    const auto target = send("Target.createTarget", {{"url", "about:blank"}});
    const auto attached = send("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}});
    session_ = attached["sessionId"].get<std::string>();
    send("Emulation.setDeviceMetricsOverride",
         {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
    send("Page.navigate", {{"url", url}});
  }

  /// The value of a JavaScript expression in the page (returned by value, as JSON).
  nlohmann::json evaluate(const std::string& expression) {
    const auto r = send("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
    if (r.contains("exceptionDetails")) throw std::runtime_error("page script failed: " + r["exceptionDetails"].dump());
    return r["result"].value("value", nlohmann::json());
  }

  /// A PNG screenshot of the page.
  std::string screenshot() {
    const auto r = send("Page.captureScreenshot", {{"format", "png"}});
    return base64_decode(r["data"].get<std::string>());
  }

  /// Sends one DevTools command (to the page once open() attached) and returns its result.
  nlohmann::json send(const std::string& method, const nlohmann::json& params, bool wait = true) {
    nlohmann::json cmd = {{"id", ++id_}, {"method", method}, {"params", params}};
    if (!session_.empty() && method.rfind("Target.", 0) != 0 && method.rfind("Browser.", 0) != 0) cmd["sessionId"] = session_;
    browser_->write(cmd.dump());
    if (!wait) return {};
    for (;;) {
      auto text = browser_->read();
      if (!text) throw std::runtime_error("chromium did not answer " + method + ": " + browser_->error());
      auto j = nlohmann::json::parse(*text, nullptr, false);
      if (!j.is_object() || !j.contains("id") || j["id"] != id_) continue;  // events and other answers
      if (j.contains("error")) throw std::runtime_error(method + " failed: " + j["error"].dump());
      return j["result"];
    }
  }

 private:
  pid_t pid_ = -1;
  std::unique_ptr<WsClient> browser_;
  std::string session_;
  int id_ = 0;
};

}  // namespace gs::test
