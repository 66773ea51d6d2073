/* noise.py: the navigation sensors' Gaussian noise. MT19937 seeded as CPython's
 * random.seed(int) (init_by_array of the seed's 32-bit words), random() of two 32-bit
 * outputs (53 bits), and Gaussian pairs by Box-Muller as CPython 3's random.gauss:
 * z = cos(2 pi u1) sqrt(-2 ln(1 - u2)), then sin(2 pi u1) sqrt(-2 ln(1 - u2)). */
#include <math.h>
#include <stdint.h>

#include "maths.h"

enum { N = 624, M = 397 };

static void init_genrand(Rng *r, uint32_t s)
{
    r->mt[0] = s;
    for (int i = 1; i < N; i++) {
        uint32_t prev = (uint32_t)r->mt[i - 1];
        r->mt[i] = (uint32_t)(1812433253u * (prev ^ (prev >> 30)) + (uint32_t)i);
    }
    r->index = N;
}

void rng_seed(Rng *r, long seed)
{
    /* random.seed(n) for an int n: the key is |n| in 32-bit words, [0] for 0 */
    uint64_t n = seed < 0 ? (uint64_t)(-(seed + 1)) + 1u : (uint64_t)seed;
    uint32_t key[2] = {(uint32_t)(n & 0xffffffffu), (uint32_t)(n >> 32)};
    int key_length = key[1] ? 2 : 1;
    init_genrand(r, 19650218u);
    int i = 1, j = 0;
    for (int k = N > key_length ? N : key_length; k; k--) {
        uint32_t prev = (uint32_t)r->mt[i - 1];
        r->mt[i] = (uint32_t)(((uint32_t)r->mt[i] ^ ((prev ^ (prev >> 30)) * 1664525u)) + key[j] + (uint32_t)j);
        i++;
        j++;
        if (i >= N) {
            r->mt[0] = r->mt[N - 1];
            i = 1;
        }
        if (j >= key_length)
            j = 0;
    }
    for (int k = N - 1; k; k--) {
        uint32_t prev = (uint32_t)r->mt[i - 1];
        r->mt[i] = (uint32_t)(((uint32_t)r->mt[i] ^ ((prev ^ (prev >> 30)) * 1566083941u)) - (uint32_t)i);
        i++;
        if (i >= N) {
            r->mt[0] = r->mt[N - 1];
            i = 1;
        }
    }
    r->mt[0] = 0x80000000u;
    r->has_next = 0;
    r->next = 0.0;
}

static uint32_t genrand_uint32(Rng *r)
{
    static const uint32_t mag01[2] = {0x0u, 0x9908b0dfu};
    uint32_t y;
    if (r->index >= N) {
        int kk;
        for (kk = 0; kk < N - M; kk++) {
            y = ((uint32_t)r->mt[kk] & 0x80000000u) | ((uint32_t)r->mt[kk + 1] & 0x7fffffffu);
            r->mt[kk] = (uint32_t)r->mt[kk + M] ^ (y >> 1) ^ mag01[y & 0x1u];
        }
        for (; kk < N - 1; kk++) {
            y = ((uint32_t)r->mt[kk] & 0x80000000u) | ((uint32_t)r->mt[kk + 1] & 0x7fffffffu);
            r->mt[kk] = (uint32_t)r->mt[kk + (M - N)] ^ (y >> 1) ^ mag01[y & 0x1u];
        }
        y = ((uint32_t)r->mt[N - 1] & 0x80000000u) | ((uint32_t)r->mt[0] & 0x7fffffffu);
        r->mt[N - 1] = (uint32_t)r->mt[M - 1] ^ (y >> 1) ^ mag01[y & 0x1u];
        r->index = 0;
    }
    y = (uint32_t)r->mt[r->index++];
    y ^= (y >> 11);
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= (y >> 18);
    return y;
}

double rng_random(Rng *r)
{
    uint32_t a = genrand_uint32(r) >> 5, b = genrand_uint32(r) >> 6;
    return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0);
}

double rng_gauss(Rng *r)
{
    if (r->has_next) {
        r->has_next = 0;
        return r->next;
    }
    double x2pi = rng_random(r) * (2.0 * 3.141592653589793);
    double g2rad = sqrt(-2.0 * log(1.0 - rng_random(r)));
    r->next = sin(x2pi) * g2rad;
    r->has_next = 1;
    return cos(x2pi) * g2rad;
}
