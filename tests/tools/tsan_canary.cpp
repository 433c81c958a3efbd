// scripts/tsan.sh checks its toolchain with this program before it trusts a
// clean run: built with -DRACE, TSan must report the unsynchronised sum;
// without, the OpenMP reduction must give no report (with GCC's libgomp, or
// libomp without its tool libarcher, it does give one: a false positive).
#include <cstdio>

int main() {
  long sum = 0;
#ifdef RACE
#pragma omp parallel for
  for (int i = 0; i < 100000; ++i) sum += i;
#else
#pragma omp parallel for reduction(+ : sum)
  for (int i = 0; i < 100000; ++i) sum += i;
#endif
  std::printf("%ld\n", sum);
  return 0;
}
