/* A small FMI 2.0 shell for the project's test FMUs (co-simulation and model exchange).
 *
 * Written from the FMI 2.0 specification for these tests (the types are the native FMUs',
 * fmus/native/fmi2.h); it is not the Modelica
 * Association's header. A model file defines NR, NI, NB, NS (number of Real, Integer,
 * Boolean, String variables, value reference = index), NX (continuous states, stored in
 * r[0..NX-1] with derivatives in r[NX..2NX-1]), NZ (event indicators), the hooks below,
 * then includes fmi2_shell.c. No global state: everything lives in the instance.
 */
#ifndef FMI2_SHELL_H
#define FMI2_SHELL_H
#include "../../fmus/native/fmi2.h" /* the types, as the native FMUs have them (fmi2EventInfo too) */


#endif
