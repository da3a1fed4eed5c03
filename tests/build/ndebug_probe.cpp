// Compiled by ctest with -DNDEBUG: must fail (see tests/CMakeLists.txt).
#include "core/SimbodyGuard.h"
int main() {
    SimTK::State s;
    return s.getNY();
}
