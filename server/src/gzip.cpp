#include "rockd/gzip.hpp"

#include <zlib.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

namespace rockd {

std::string gzip(std::string_view data, int level) {
  z_stream z{};
  // windowBits 15 + 16: a gzip header and trailer instead of zlib's; memLevel 8 is the default.
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2");
  // Into 256 KiB pieces, then one string of exactly the compressed size: the transient memory is
  // the compressed bytes twice at most, not deflateBound (about the input's size) zero-filled and
  // then copied down (an OBJ body at 81,920 triangles: 5.4 MB each time).
  constexpr std::size_t kPiece = std::size_t{256} << 10;
  std::vector<std::unique_ptr<Bytef[]>> pieces;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  int rc = Z_OK;
  while (rc == Z_OK) {
    pieces.push_back(std::make_unique_for_overwrite<Bytef[]>(kPiece));
    z.next_out = pieces.back().get();
    z.avail_out = static_cast<uInt>(kPiece);
    rc = deflate(&z, Z_FINISH);  // Z_OK: the piece is full, more to come
  }
  const std::size_t total = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate");
  std::string out;
  out.reserve(total);
  for (std::size_t i = 0; i < pieces.size(); ++i)
    out.append(reinterpret_cast<const char*>(pieces[i].get()), std::min(kPiece, total - i * kPiece));
  return out;
}

}  // namespace rockd
