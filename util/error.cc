#include "util/error.h"

#include <cstdio>
#include <cstdlib>

namespace sleight {

void AssertFail(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "sleight: internal error at %s:%d: %s (%s)\n", file, line, msg, expr);
  std::abort();
}

}  // namespace sleight
