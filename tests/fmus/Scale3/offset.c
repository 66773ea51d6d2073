/* The second SourceFileSet of Scale3: OFFSET_TEXT is its own PreprocessorDefinition, and
 * strdup is POSIX, declared only where the importer compiles C99 with POSIX (gnu99). */
#ifndef OFFSET_TEXT
#error "OFFSET_TEXT is defined by sources/buildDescription.xml"
#endif
#include <stdlib.h>
#include <string.h>
#include "scale.h"

double scale_offset(void) {
    char *text = strdup(OFFSET_TEXT);
    double x = text ? strtod(text, NULL) : 0.0;
    free(text);
    return x;
}
