/* Feedthrough.c as an FMI 1.0 co-simulation FMU (Feedthrough1.xml): every FMI 1.0 type in
 * and straight out. Its model description declares the outputs' direct dependencies three
 * ways (FMI 1.0 fmiScalarVariable.xsd: no <DirectDependency>: on every input; a list: on
 * those; an empty one: on none). */
#define MODEL_IDENTIFIER Feedthrough1
#define FMI1_CS
#define SHELL "fmi1_shell.c"
#include "Feedthrough.c"
