// rockd/problem.hpp — errors as application/problem+json (RFC 9457).
#pragma once

#include <httplib.h>

#include <string>

namespace rockd {

// The reason phrase of a status ("Request Header Fields Too Large").
const char* problem_title(int status);
// The body {"type", "title", "status", "detail"[, "param"]}, one line.
std::string problem_json(int status, const std::string& detail, const std::string& param = "");
// Sets status, Content-Type and a body {"type", "title", "status", "detail"[, "param"]}.
void send_problem(httplib::Response& res, int status, const std::string& detail, const std::string& param = "");

}  // namespace rockd
