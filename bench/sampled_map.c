/* The exact sampled-data map with dry friction, in plain C, for the same-run comparison in
 * bench/sampled_map_vs_c.py. Same equations as crates/stiction/src/analysis/sampled_map.rs:
 * m x'' + c x' + F sgn(x') = u_j, u_j = -kp x_j (ZOH), closed form between velocity zeros,
 * stick test |u| <= F at a zero. Prints steps/s (median of 5) and a checksum. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef struct { double m, c, f, kp, ts; } drive;

static void advance(const drive *d, double *x, double *v, double a, double t) {
    double lam = d->c / d->m, vinf = a / d->c, ome = -expm1(-lam * t);
    *x = *x + vinf * t + (*v - vinf) * ome / lam;
    *v = vinf + (*v - vinf) * (1.0 - ome);
}

static void interval(const drive *d, double *x, double *v, double u) {
    double rem = d->ts;
    for (int it = 0; it < 4 && rem > 0.0; it++) {
        double s;
        if (*v == 0.0) {
            if (fabs(u) <= d->f) return;
            s = u > 0 ? 1.0 : -1.0;
        } else s = *v > 0 ? 1.0 : -1.0;
        double a = u - d->f * s;
        if (*v * a < 0.0) {
            double tz = (d->m / d->c) * log1p(-d->c * *v / a);
            if (tz < rem) { double vv = *v; advance(d, x, &vv, a, tz); *v = 0.0; rem -= tz; continue; }
        }
        advance(d, x, v, a, rem);
        return;
    }
}

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(double *)a, y = *(double *)b; return (x > y) - (x < y); }

int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    long starts = argc > 2 ? atol(argv[2]) : 64;
    double f = (argc > 3 && argv[3][0] == 's') ? 1e-4 : 0.05; /* "sliding" or "mixed" */
    drive d = {1.0, 0.1, f, 4.0, 0.05};
    double walls[5], check = 0.0;
    long per = n / starts;
    for (int r = 0; r < 5; r++) {
        double t0 = now();
        check = 0.0;
        for (long k = 0; k < starts; k++) {
            double x = 0.2 + 0.8 * (double)k / (double)starts, v = 0.0, acc = 0.0;
            for (long j = 0; j < per; j++) { interval(&d, &x, &v, -d.kp * x); acc += x; }
            check += acc;
        }
        walls[r] = now() - t0;
    }
    qsort(walls, 5, sizeof(double), cmp);
    printf("{\"steps\":%ld,\"checksum\":%.17e,\"steps_per_s\":%e}\n", per * starts, check, (double)(per * starts) / walls[2]);
    return 0;
}
