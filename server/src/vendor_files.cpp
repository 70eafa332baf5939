#include "rockd/vendor_files.hpp"

#include <fstream>
#include <sstream>
#include <vector>

namespace rockd {
namespace {

// "a/b/../c/./d.js" → "a/c/d.js"; nullopt when it climbs above the root.
std::optional<std::string> normalize(std::string_view path) {
  std::vector<std::string_view> parts;
  while (!path.empty()) {
    const std::size_t slash = path.find('/');
    const std::string_view part = path.substr(0, slash);
    if (part == "..") {
      if (parts.empty()) return std::nullopt;
      parts.pop_back();
    } else if (!part.empty() && part != ".") {
      parts.push_back(part);
    }
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash + 1);
  }
  std::string out;
  for (const auto& p : parts) out.append(out.empty() ? "" : "/").append(p);
  return out;
}

// The relative specifiers a module imports: `from './x.js'`, `import './x.js'`, `import('./x.js')`.
std::vector<std::string> relative_imports(const std::string& source) {
  std::vector<std::string> out;
  for (std::size_t at = 0; (at = source.find("./", at)) != std::string::npos; ++at) {
    // A specifier starts right after a quote: './x' or '../x'.
    std::size_t start = at;
    if (start > 0 && source[start - 1] == '.') --start;
    if (start == 0) continue;
    const char quote = source[start - 1];
    if (quote != '\'' && quote != '"') continue;
    const std::size_t end = source.find(quote, start);
    if (end == std::string::npos || end - start > 200) continue;
    // Only what follows an import keyword (`from`, `import`, `import(`) is a module.
    std::size_t k = start - 1;
    while (k > 0 && (source[k - 1] == ' ' || source[k - 1] == '(')) --k;
    const std::string_view before(source.data() + (k >= 6 ? k - 6 : 0), k >= 6 ? 6 : k);
    if (!before.ends_with("from") && !before.ends_with("import")) continue;
    out.emplace_back(source.substr(start, end - start));
  }
  return out;
}

}  // namespace

std::optional<VendorFiles> VendorFiles::load(const std::string& package_dir, std::string& error) {
  VendorFiles v;
  std::vector<std::string> todo(std::begin(kEntries), std::end(kEntries));
  while (!todo.empty()) {
    const std::string path = todo.back();
    todo.pop_back();
    if (v.files_.count(path)) continue;
    std::ifstream in(package_dir + "/" + path, std::ios::binary);
    if (!in) {
      error = "cannot read " + package_dir + "/" + path;
      return std::nullopt;
    }
    std::ostringstream bytes;
    bytes << in.rdbuf();
    std::string source = bytes.str();
    const std::string dir = path.substr(0, path.rfind('/') + 1);
    for (const std::string& spec : relative_imports(source)) {
      const auto target = normalize(dir + spec);
      if (!target) {
        error = path + " imports " + spec + ", outside the package";
        return std::nullopt;
      }
      todo.push_back(*target);
    }
    v.files_.emplace(path, std::move(source));
  }
  return v;
}

const std::string* VendorFiles::find(std::string_view path) const {
  const auto it = files_.find(path);
  return it == files_.end() ? nullptr : &it->second;
}

std::size_t VendorFiles::bytes() const {
  std::size_t n = 0;
  for (const auto& [path, body] : files_) n += body.size();
  return n;
}

}  // namespace rockd
