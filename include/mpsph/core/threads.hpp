#pragma once
// Threads within a rank (OpenMP). The count is OpenMP's: OMP_NUM_THREADS,
// else every core the rank may run on. Loops split work items (tree groups,
// SPH target runs) between threads; each item writes only its own targets
// and any sum over items is formed in item order afterwards, so results do
// not depend on the thread count.

#include <cstddef>
#include <exception>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mpsph {

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// body(state, k) for every k in [0, n), spread over the threads with a
// dynamic schedule; `make_state()` gives each thread its scratch (a walk's
// lists, a neighbour group). An exception from body is rethrown once the
// loop is done: the one of the smallest k, which a serial loop would have
// met first.
template <class MakeState, class Body>
void parallel_for(std::size_t n, MakeState&& make_state, Body&& body) {
  std::exception_ptr error;
  std::size_t error_k = n;
#pragma omp parallel if (n > 1)
  {
    auto state = make_state();
#pragma omp for schedule(dynamic, 1)
    for (std::size_t k = 0; k < n; ++k) {
      try {
        body(state, k);
      } catch (...) {
#pragma omp critical(mpsph_parallel_for_error)
        if (k < error_k) {
          error_k = k;
          error = std::current_exception();
        }
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace mpsph
