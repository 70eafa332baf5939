// rockd/vendor_files.hpp — the few files of the three npm package that the gallery's 3D view
// loads, read into memory at start-up and served by exact path.
//
// Serving a directory (httplib's mount point) served the whole package, package.json included,
// answered Range requests, and took "%00" in a path as the end of it. The gallery needs four
// entry modules and what they import; nothing else under /vendor/three exists for a client.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace rockd {

class VendorFiles {
 public:
  // The entry modules the gallery imports (server/web/index.html), relative to the package.
  static constexpr std::string_view kEntries[] = {
      "build/three.module.js",
      "examples/jsm/loaders/GLTFLoader.js",
      "examples/jsm/libs/meshopt_decoder.module.js",
      "examples/jsm/controls/OrbitControls.js",
  };

  // Reads the entries under `package_dir` and every module they import by a relative path,
  // transitively. Fails (with the reason) when a file is missing or an import leaves the package.
  static std::optional<VendorFiles> load(const std::string& package_dir, std::string& error);

  // The file at a path relative to the package ("build/three.module.js"), or null.
  const std::string* find(std::string_view path) const;
  std::size_t size() const { return files_.size(); }
  std::size_t bytes() const;

 private:
  std::map<std::string, std::string, std::less<>> files_;
};

}  // namespace rockd
