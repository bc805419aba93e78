// A program with a deliberate defect per option, built with the rest of the
// sanitizer subset: mp_asan_smoke runs it in the sanitizer pass to show that
// a finding of AddressSanitizer or UndefinedBehaviorSanitizer fails that
// pass (a sanitizer pass that cannot fail proves nothing).
//
//   sanitizer_canary --heap-overflow    reads one int past a heap array
//   sanitizer_canary --signed-overflow  computes INT_MAX + 8
//   sanitizer_canary --clean            does neither: exit 0
//
// Exit 2 on bad usage. Without the sanitizers the defects go unnoticed (the
// result of the overflowing read is undefined, which is the point).
#include <climits>
#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sanitizer_canary --heap-overflow|--signed-overflow|--clean\n");
    return 2;
  }
  volatile int index = 8;  // volatile: the compiler cannot see the defect coming
  if (std::strcmp(argv[1], "--heap-overflow") == 0) {
    std::vector<int> values(8, 0);
    return values.data()[index] == 12345 ? 3 : 0;
  }
  if (std::strcmp(argv[1], "--signed-overflow") == 0) {
    volatile int big = INT_MAX;
    const int sum = big + index;
    return sum == 0 ? 3 : 0;
  }
  if (std::strcmp(argv[1], "--clean") == 0) return 0;
  std::fprintf(stderr, "sanitizer_canary: unknown option %s\n", argv[1]);
  return 2;
}
