/* Python's repr() of floats and lists of floats: the native FMUs' messages read as their
 * pythonfmu twins' do (the shortest digits that read back as the same double; fixed
 * notation for exponents -4 to 15, else d.ddde+XX). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "maths.h"

void py_float(char *buf, size_t size, double x)
{
    if (isnan(x)) {
        snprintf(buf, size, "nan");
        return;
    }
    if (isinf(x)) {
        snprintf(buf, size, x < 0 ? "-inf" : "inf");
        return;
    }
    char e[40];
    for (int p = 1; p <= 17; p++) {
        snprintf(e, sizeof e, "%.*e", p - 1, x);
        if (strtod(e, NULL) == x)
            break;
    }
    /* e = [-]d[.ddd]e(+|-)XX */
    const char *s = e;
    int negative = *s == '-';
    if (negative)
        s++;
    char digits[24];
    int n = 0;
    for (; *s && *s != 'e'; s++)
        if (*s != '.' && n < 23)
            digits[n++] = *s;
    digits[n] = '\0';
    int exp = atoi(s + 1);
    char out[48];
    int k = 0;
    if (negative)
        out[k++] = '-';
    if (exp >= -4 && exp < 16) {
        if (exp >= 0) {
            for (int i = 0; i <= exp; i++)
                out[k++] = i < n ? digits[i] : '0';
            out[k++] = '.';
            if (n > exp + 1)
                for (int i = exp + 1; i < n; i++)
                    out[k++] = digits[i];
            else
                out[k++] = '0';
        } else {
            out[k++] = '0';
            out[k++] = '.';
            for (int i = 0; i < -exp - 1; i++)
                out[k++] = '0';
            for (int i = 0; i < n; i++)
                out[k++] = digits[i];
        }
        out[k] = '\0';
    } else {
        out[k++] = digits[0];
        if (n > 1) {
            out[k++] = '.';
            for (int i = 1; i < n; i++)
                out[k++] = digits[i];
        }
        snprintf(out + k, sizeof out - (size_t)k, "e%c%02d", exp < 0 ? '-' : '+', abs(exp));
    }
    snprintf(buf, size, "%s", out);
}

void py_list(char *buf, size_t size, const double *v, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    used += (size_t)snprintf(buf, size, "[");
    for (size_t i = 0; i < n && used < size; i++) {
        char x[32];
        py_float(x, sizeof x, v[i]);
        used += (size_t)snprintf(buf + used, size - used, "%s%s", i ? ", " : "", x);
    }
    if (used < size)
        snprintf(buf + used, size - used, "]");
}
