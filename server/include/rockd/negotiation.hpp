// rockd/negotiation.hpp — content negotiation from Accept and Accept-Encoding (RFC 9110 §12).
#pragma once

#include <optional>
#include <string_view>

#include "rock/params.hpp"

namespace rockd {

// The body format an Accept header asks for: the supported type with the highest q (ties go to
// the earlier one), with */* and model/* meaning GLB. An empty header means GLB. nullopt when
// the header accepts none of them (the caller answers 406).
std::optional<rock::Format> format_from_accept(std::string_view accept);

// Whether Accept-Encoding allows gzip (gzip or * with q > 0, and gzip not refused with q=0).
bool accepts_gzip(std::string_view accept_encoding);

}  // namespace rockd
