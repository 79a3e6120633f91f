// CPU time of the calling thread, for the benchmark programs.
#pragma once

#include <time.h>

namespace mops::bench {

inline double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace mops::bench
