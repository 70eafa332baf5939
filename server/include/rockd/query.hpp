// rockd/query.hpp — strict parsing of a raw query string into (name, value) pairs.
//
// The raw target is parsed here rather than taking httplib's lenient params: a malformed percent
// escape, a name without '=' or a control character is a 400 naming the parameter, and duplicates
// survive so parse_params can reject them. Empty segments ("a=1&&b=2", a trailing '&') are skipped.
#pragma once

#include <string_view>
#include <vector>

#include "rock/params.hpp"

namespace rockd {

// Splits "path?query" and parses the query. Only the query part is looked at.
rock::Expected<std::vector<rock::RawParam>> parse_query(std::string_view target);

}  // namespace rockd
