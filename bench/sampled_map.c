/* The exact sampled-data map with dry friction, in plain C, for the same-run comparison in
 * bench/sampled_map_vs_c.py (built there with gcc -O3). Same equations as crates/stiction/src/analysis/sampled_map.rs:
 * m x'' + c x' + F sgn(x') = u_j, u_j = -kp x_j (ZOH), closed form between velocity zeros,
 * stick test |u| <= F at a zero. Prints steps/s (median of 5) and a checksum. The undamped
 * parabola is x + v t + a t^2/2m, its fastest form for gcc and (with t^2/2m precomputed)
 * for LLVM: stiction uses the same arithmetic, and the checksums agree bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef struct { double m, c, f, kp, ts; } drive;
/* reciprocals precomputed once, as in stiction: divisions on the loop-carried chain would set the speed */
static double inv_m, inv_two_m, inv_c, m_over_c;

/* g(z) = (z - 1 + e^-z)/z^2: series below 0.1, else closed form (as in stiction) */
static double g(double z) {
    static const double c[9] = {1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040, 1.0 / 40320, 1.0 / 362880, 1.0 / 3628800};
    if (z < 0.1) { double acc = 0.0; for (int k = 8; k >= 0; k--) acc = acc * -z + c[k]; return acc; }
    return (z + expm1(-z)) / (z * z);
}

static void advance(const drive *d, double *x, double *v, double a, double t) {
    if (d->c == 0.0) { *x = *x + *v * t + a * (t * t * inv_two_m); *v = *v + a * (t * inv_m); return; }
    double lam = d->c / d->m, ome = -expm1(-lam * t);
    *x = *x + *v * (ome * m_over_c) + a * (t * t * g(lam * t) * inv_m);
    *v = *v * (1.0 - ome) + a * (ome * inv_c);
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
            double tz = d->c > 0.0 ? m_over_c * log1p(-d->c * *v / a) : -d->m * *v / a;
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
    /* "mixed" (c 0.1, F 0.05, kp 4), "sliding" (c 0.1, F 1e-4, kp 4), "undamped" (c 0, F 1e-3, kp 1) */
    const char *cs = argc > 3 ? argv[3] : "mixed";
    drive d = {1.0, 0.1, 0.05, 4.0, 0.05};
    if (cs[0] == 's') d.f = 1e-4;
    if (cs[0] == 'u') { d.c = 0.0; d.f = 1e-3; d.kp = 1.0; }
    /* the parameters are run-time values, as in stiction (read from a file): without this
     * gcc folds m = 1 and 2m = 2 into the loop and drops its divisions */
    volatile drive opaque = d;
    d = opaque;
    inv_m = 1.0 / d.m; inv_two_m = 0.5 / d.m; inv_c = 1.0 / d.c; m_over_c = d.m / d.c;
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
