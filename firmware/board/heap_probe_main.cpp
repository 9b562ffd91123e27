// Must NOT link: the target has no heap, so malloc and operator new have no
// definition (host_tests/firmware checks that this link fails, and why).
// The pointers escape through volatiles so the compiler cannot elide them.
#include <cstddef>
#include <cstdlib>
#include <new>

void* volatile g_from_malloc = nullptr;
int* volatile g_from_new = nullptr;

int main() {
  g_from_malloc = std::malloc(16);
  g_from_new = new int(3);
  return g_from_malloc != nullptr ? 0 : 1;
}
