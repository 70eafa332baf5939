// rockd/gzip.hpp — gzip (RFC 1952) of a whole body through zlib, at a fixed level so that the
// compressed bytes, like the originals, are the same in every process.
#pragma once

#include <string>
#include <string_view>

namespace rockd {
std::string gzip(std::string_view data, int level = 6);
}
