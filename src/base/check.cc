#include "base/check.h"

#include <cstdio>
#include <cstdlib>

namespace adit {

void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, condition);
  std::abort();
}

}  // namespace adit
