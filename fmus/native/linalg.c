/* linalg.py: small dense linear algebra. */
#include <math.h>

#include "maths.h"

void matvec(const double *A, size_t n, size_t m, const double *x, double *y)
{
    for (size_t i = 0; i < n; i++) {
        double s = 0.0;  /* Python's sum() starts at 0 */
        for (size_t j = 0; j < m; j++)
            s += A[i * m + j] * x[j];
        y[i] = s;
    }
}

void matvec6(const double A[6][6], const double x[6], double y[6])
{
    for (int i = 0; i < 6; i++) {
        const double *r = A[i];
        y[i] = 0.0 + r[0] * x[0] + r[1] * x[1] + r[2] * x[2] + r[3] * x[3] + r[4] * x[4] + r[5] * x[5];
    }
}

int inverse6(const double A[6][6], double Ainv[6][6])
{
    enum { n = 6 };
    double M[n][2 * n];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 2 * n; j++)
            M[i][j] = j < n ? A[i][j] : (j - n == i ? 1.0 : 0.0);
    for (int c = 0; c < n; c++) {
        int p = c;  /* the first row of the largest |M[r][c]|, as Python's max() */
        for (int r = c + 1; r < n; r++)
            if (fabs(M[r][c]) > fabs(M[p][c]))
                p = r;
        if (fabs(M[p][c]) < 1e-300)
            return -1;
        for (int j = 0; j < 2 * n; j++) {
            double t = M[c][j];
            M[c][j] = M[p][j];
            M[p][j] = t;
        }
        double piv = M[c][c];
        for (int j = 0; j < 2 * n; j++)
            M[c][j] = M[c][j] / piv;
        for (int r = 0; r < n; r++) {
            if (r != c && M[r][c] != 0.0) {
                double f = M[r][c];
                for (int j = 0; j < 2 * n; j++)
                    M[r][j] = M[r][j] - f * M[c][j];
            }
        }
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Ainv[i][j] = M[i][n + j];
    return 0;
}

int all_finite(const double *v, size_t n)
{
    return first_not_finite(v, n) < 0;
}

int first_not_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return (int)i;
    return -1;
}
