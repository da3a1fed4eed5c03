// Compiled with the include roots of the forces layer only (tests/build): a
// header of the layer or below is found; a header of a layer above is not,
// so an include that climbs fails to build.
#include "core/Plant.h"
#include "forces/ShaftSpringDamper.h"
#ifdef AMT_PROBE_CLIMB
#include "model/Driveline.h"
#endif
int main() { return 0; }
