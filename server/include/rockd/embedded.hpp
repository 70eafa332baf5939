// rockd/embedded.hpp — files compiled into the binary (cmake/embed.cmake), so that rockd needs
// nothing beside itself at run time.
#pragma once

#include <string_view>

namespace rockd::embedded {
extern const std::string_view openapi_yaml;  // api/openapi.yaml
extern const std::string_view gallery_html;  // server/web/index.html
}  // namespace rockd::embedded
