#include "rockd/negotiation.hpp"

#include <charconv>
#include <string>

namespace rockd {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return out;
}

// Calls f(token, q) for each comma-separated element "token;q=0.5;other=x".
template <class F>
void for_each_element(std::string_view header, F f) {
  while (!header.empty()) {
    const auto comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    header = comma == std::string_view::npos ? std::string_view{} : header.substr(comma + 1);
    const auto semi = item.find(';');
    const std::string token = lower(trim(item.substr(0, semi)));
    double q = 1;
    std::string_view params = semi == std::string_view::npos ? std::string_view{} : item.substr(semi + 1);
    while (!params.empty()) {
      const auto next = params.find(';');
      const std::string_view p = trim(params.substr(0, next));
      params = next == std::string_view::npos ? std::string_view{} : params.substr(next + 1);
      if (p.size() > 2 && (p[0] == 'q' || p[0] == 'Q') && p[1] == '=') {
        double v = 0;
        const auto [ptr, ec] = std::from_chars(p.data() + 2, p.data() + p.size(), v);
        q = (ec == std::errc() && v >= 0 && v <= 1) ? v : 0;
      }
    }
    if (!token.empty()) f(token, q);
  }
}

}  // namespace

std::optional<rock::Format> format_from_accept(std::string_view accept) {
  if (trim(accept).empty()) return rock::Format::glb;
  std::optional<rock::Format> best;
  double best_q = 0;
  for_each_element(accept, [&](const std::string& type, double q) {
    std::optional<rock::Format> f;
    if (type == "model/gltf-binary" || type == "model/*" || type == "*/*")
      f = rock::Format::glb;
    else if (type == "model/gltf+json")
      f = rock::Format::gltf;
    else if (type == "model/obj")
      f = rock::Format::obj;
    // Exact types outrank wildcards at equal q (RFC 9110 §12.5.1 specificity).
    const double rank = q + (type.find('*') == std::string::npos ? 1e-6 : 0);
    if (f && q > 0 && rank > best_q) {
      best = f;
      best_q = rank;
    }
  });
  return best;
}

bool accepts_gzip(std::string_view accept_encoding) {
  double gzip_q = -1, star_q = -1;
  for_each_element(accept_encoding, [&](const std::string& coding, double q) {
    if (coding == "gzip" || coding == "x-gzip")
      gzip_q = q;
    else if (coding == "*")
      star_q = q;
  });
  return gzip_q > 0 || (gzip_q < 0 && star_q > 0);
}

}  // namespace rockd
