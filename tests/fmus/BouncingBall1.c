/* BouncingBall.c as an FMI 1.0 model-exchange FMU (BouncingBall1.xml): its state event. */
#define MODEL_IDENTIFIER BouncingBall1
#define SHELL "fmi1_shell.c"
#include "BouncingBall.c"
