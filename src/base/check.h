// Always-on assertions for programmer errors (also in Release builds). Operating errors --
// bad bytes, missing files, a dropped sensor -- are values (base/error.h), never checks.
#pragma once

namespace adit {

[[noreturn]] void CheckFailed(const char* file, int line, const char* condition);

}  // namespace adit

#define ADIT_CHECK(condition)                                  \
  do {                                                         \
    if (!(condition)) ::adit::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)
