/* The FMI shell a component file includes last: FMI 2.0, or FMI 3.0 when compiled with -DFMI3. */
#ifdef FMI3
#include "fmi3_shell.c"
#else
#include "fmi2_shell.c"
#endif
