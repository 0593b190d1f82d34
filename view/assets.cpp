#include "view/assets.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gs::embedded {
extern const char* const view_index_html;
extern const char* const view_js;
extern const char* const view_css;
extern const char* const view_compare_js;
extern const char* const view_log_bar_js;
}  // namespace gs::embedded

namespace gs::view {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& path, const std::string& hint) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + hint);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

fs::path default_three_dir() {
  if (const char* dir = std::getenv("GAITSWARM_THREE_DIR"); dir && *dir) return dir;
  return "/usr/share/javascript/three";
}

Assets load_assets(const fs::path& three_dir, const fs::path& web_dir) {
  const std::string js = "text/javascript; charset=utf-8";
  const std::string package = " (Three.js: install Debian's libjs-three, or point --three-dir at its folder)";
  Assets a;
  // NOTE: libjs-three 111 ships the classic scripts: build/three.min.js defines the THREE global
  // and examples/js/controls/OrbitControls.js adds THREE.OrbitControls to it.
  a["/three/three.min.js"] = {js, read_file(three_dir / "build" / "three.min.js", package)};
  a["/three/OrbitControls.js"] = {js, read_file(three_dir / "examples" / "js" / "controls" / "OrbitControls.js", package)};
  if (web_dir.empty()) {
    a["/"] = {"text/html; charset=utf-8", embedded::view_index_html};
    a["/view.js"] = {js, embedded::view_js};
    a["/view.css"] = {"text/css; charset=utf-8", embedded::view_css};
    a["/compare.js"] = {js, embedded::view_compare_js};
    a["/log_bar.js"] = {js, embedded::view_log_bar_js};
  } else {
    a["/"] = {"text/html; charset=utf-8", read_file(web_dir / "index.html", "")};
    a["/view.js"] = {js, read_file(web_dir / "view.js", "")};
    a["/view.css"] = {"text/css; charset=utf-8", read_file(web_dir / "view.css", "")};
    a["/compare.js"] = {js, read_file(web_dir / "compare.js", "")};
    a["/log_bar.js"] = {js, read_file(web_dir / "log_bar.js", "")};
  }
  a["/index.html"] = a["/"];
  return a;
}

}  // namespace gs::view
