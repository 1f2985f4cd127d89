#pragma once

#include <cstdio>
#include <cstdlib>

// ECAIF_DEMAND(condition) aborts with file and line when an internal invariant is broken.
// It is always on (Release too). Bad user input is not an invariant: throw instead.
#define ECAIF_DEMAND(condition)                                                                 \
  do {                                                                                          \
    if (!(condition)) {                                                                         \
      std::fprintf(stderr, "%s:%d: ECAIF_DEMAND(%s) failed\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                             \
    }                                                                                           \
  } while (0)
