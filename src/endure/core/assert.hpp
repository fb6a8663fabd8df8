// Invariant checks: on in debug and sanitizer builds, compiled out in Release (design.md, errors).
#pragma once

#include <cstdio>
#include <cstdlib>

#if !defined(NDEBUG) || defined(ENDURE_FORCE_ASSERTS)
#define ENDURE_ASSERT(cond, msg)                                                                  \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::fprintf(stderr, "%s:%d: invariant broken: %s (%s)\n", __FILE__, __LINE__, msg, #cond); \
      std::abort();                                                                               \
    }                                                                                             \
  } while (false)
#define ENDURE_ASSERTS_ON 1
#else
#define ENDURE_ASSERT(cond, msg) \
  do {                           \
    (void)sizeof(cond);          \
  } while (false)
#define ENDURE_ASSERTS_ON 0
#endif
