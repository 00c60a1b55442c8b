/* bench_util.h - timing, medians and checksums shared by the benchmark programs. */
#ifndef OCC_BENCH_UTIL_H
#define OCC_BENCH_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include "occusim/sim.h"
#include "util/fnv.h"

/* Monotonic wall time, s. */
static inline double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of n values (sorts them in place). */
static inline double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* FNV-1a over pos, rot, vel, angvel of every link origin, continued from h. */
static inline uint64_t bench_state_hash(uint64_t h, const occ_model *m, const occ_data *d)
{
    static const double origin[3] = {0, 0, 0};
    for (int b = 0; b < m->n_bodies; b++) {
        occ_kinematics k;
        occ_data_point_kinematics(d, b, origin, &k);
        h = occ_fnv1a(h, k.pos, sizeof k.pos);
        h = occ_fnv1a(h, k.rot, sizeof k.rot);
        h = occ_fnv1a(h, k.vel, sizeof k.vel);
        h = occ_fnv1a(h, k.angvel, sizeof k.angvel);
    }
    return h;
}

#endif
