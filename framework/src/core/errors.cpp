// Error types (errors.hpp): one Issue per problem, and InputError carrying all of them.
#include <wetbed/kernel/errors.hpp>

#include <utility>

namespace wetbed {

std::string Issue::str() const {
  std::string s = path.empty() ? message : path + ": " + message;
  if (!value.empty()) s += " (got " + value + ")";
  return s;
}

namespace {
// what() lists every issue, one per line, so a caller printing it shows them all.
std::string join_issues(const std::vector<Issue> &issues) {
  if (issues.empty()) return "invalid input";
  std::string s;
  for (const Issue &i : issues) {
    if (!s.empty()) s += '\n';
    s += i.str();
  }
  return s;
}
}  // namespace

InputError::InputError(std::vector<Issue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

// A single message is kept as one path-less issue, so issues() is never empty.
InputError::InputError(const std::string &message)
    : std::runtime_error(message), issues_{Issue{"", "", message}} {}

}  // namespace wetbed
