// Must NOT link: an image that allocates. The test board.mps2.heap_is_a_link_error builds it and
// passes only if the link stops at the no-heap rule of boards/common/cortex_m/heap_forbidden.ld.
#include <cstdlib>

int main() {
  void* p = std::malloc(16);
  return p != nullptr ? 0 : 1;
}
