#include "rockd/problem.hpp"

#include <nlohmann/json.hpp>

namespace rockd {

const char* problem_title(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 406:
      return "Not Acceptable";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    default:
      return status < 500 ? "Client Error" : "Server Error";
  }
}

std::string problem_json(int status, const std::string& detail, const std::string& param) {
  nlohmann::json body = {
      {"type", "about:blank"}, {"title", problem_title(status)}, {"status", status}, {"detail", detail}};
  if (!param.empty()) body["param"] = param;
  // error_handler_t::replace: the detail may echo user bytes that are not valid UTF-8.
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void send_problem(httplib::Response& res, int status, const std::string& detail, const std::string& param) {
  res.status = status;
  res.set_content(problem_json(status, detail, param), "application/problem+json");
  res.set_header("Cache-Control", "no-store");
}

}  // namespace rockd
