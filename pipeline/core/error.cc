// Implementation of the error tiers declared in error.h.
#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace aeroid {
namespace {
std::string Compose(const std::string& where, const std::string& problem,
                    const std::string& what_to_do) {
  std::string s;
  if (!where.empty()) s.append(where).append(": ");
  s.append(problem);
  if (!what_to_do.empty()) s.append(". ").append(what_to_do);
  return s;
}
}  // namespace

InputError::InputError(std::string where, std::string problem, std::string what_to_do)
    : std::runtime_error(Compose(where, problem, what_to_do)),
      where_(std::move(where)),
      problem_(std::move(problem)),
      what_to_do_(std::move(what_to_do)) {}

void FailCheck(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr,
               "aeroid internal error (a bug, please report it): %s:%d: check '%s' failed%s%s\n",
               file, line, condition, message.empty() ? "" : ": ", message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace aeroid
