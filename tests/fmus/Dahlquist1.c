/* Dahlquist.c as an FMI 1.0 co-simulation FMU (Dahlquist1.xml). */
#define MODEL_IDENTIFIER Dahlquist1
#define FMI1_CS
#define SHELL "fmi1_shell.c"
#include "Dahlquist.c"
