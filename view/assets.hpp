// The files the view's web server answers with: the page (index.html, view.js, view.css,
// compiled into the program, or read from a folder for work on the page) and Three.js with its
// OrbitControls from Debian's libjs-three, read from where the package installs them. Nothing is
// fetched from the network, at build time or at run time.
#pragma once

#include <filesystem>
#include <string>

#include "view/web_server.hpp"

namespace gs::view {

/// Where libjs-three puts Three.js: $GAITSWARM_THREE_DIR when set, else /usr/share/javascript/three.
[[nodiscard]] std::filesystem::path default_three_dir();

/// The page and its scripts: "/" (index.html), "/view.js", "/view.css", "/three/three.min.js",
/// "/three/OrbitControls.js". The page comes from `web_dir` when it is not empty, else from the
/// copy compiled in. Throws std::runtime_error naming the file (and the package to install)
/// when one cannot be read.
[[nodiscard]] Assets load_assets(const std::filesystem::path& three_dir, const std::filesystem::path& web_dir = {});

}  // namespace gs::view
