/* Found only through the IncludeDirectory of Scale3's buildDescription.xml. */
#ifndef SCALE_H
#define SCALE_H
#define SCALE_BIAS 0.25
double scale_offset(void); /* offset.c: OFFSET_TEXT read as a number */
#endif
