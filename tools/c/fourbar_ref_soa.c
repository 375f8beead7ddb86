/* fourbar_ref.c compiled the structure-of-arrays way: a block of B designs per
 * sample loop, so that gcc -O3 -march=native vectorises the loop over designs.
 *
 * The formulas and conventions are those of fourbar_ref.c (read it first); here
 * the per-design constants live in arrays of BLOCK lanes, the sample loop is the
 * outer loop and the loop over the block's designs the inner one, with no branch
 * in it: a design that cannot be assembled at a sample is a mask (bad[b]), its
 * square root taken of 0, and its row set to inf at the end. Written by hand for
 * tools/bench_evaluator.py (the fair C counterpart of a vectorised kernel).
 */
#include <math.h>

#define BLOCK 8

static int physical(const double *x)
{
    static const int pos[] = {0, 1, 2, 3, 7, 8, 9, 10, 11, 12};
    for (int k = 0; k < 16; k++)
        if (!isfinite(x[k])) return 0;
    for (int k = 0; k < 10; k++)
        if (!(x[pos[k]] > 0.0)) return 0;
    for (int k = 13; k < 16; k++)
        if (!(x[k] >= 0.0)) return 0;
    return 1;
}

/* nb <= BLOCK designs X (nb, 16) -> out (nb, 12). */
static void block(const double *X, int nb, const double *c1v, const double *s1v, long m,
                  double w1, double g, double *out)
{
    double L1[BLOCK], L2[BLOCK], L3[BLOCK], L4[BLOCK], m1[BLOCK], m2[BLOCK], m3[BLOCK];
    double J2[BLOCK], J3[BLOCK], d1[BLOCK], d2[BLOCK], d3[BLOCK];
    double ca1[BLOCK], sa1[BLOCK], ca2[BLOCK], sa2[BLOCK], ca3[BLOCK], sa3[BLOCK];
    double kk[BLOCK], h3[BLOCK], iL2[BLOCK], acc[12][BLOCK];
    int ok[BLOCK];
    long bad[BLOCK];
    const double w1s = w1 * w1;
    for (int b = 0; b < BLOCK; b++) {
        /* unused lanes repeat the first design, so every lane computes finite numbers */
        const double *x = X + 16 * (b < nb ? b : 0);
        ok[b] = physical(x);
        const double *y = ok[b] ? x : X;  /* garbage-free lane for a non-physical row */
        if (!ok[b]) {
            static const double unit[16] = {1, 1, 1, 1.5, 0, 0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0};
            y = unit;
        }
        L1[b] = y[0]; L2[b] = y[1]; L3[b] = y[2]; L4[b] = y[3];
        m1[b] = y[7]; m2[b] = y[8]; m3[b] = y[9]; J2[b] = y[11]; J3[b] = y[12];
        d1[b] = y[13]; d2[b] = y[14]; d3[b] = y[15];
        ca1[b] = cos(y[4]); sa1[b] = sin(y[4]); ca2[b] = cos(y[5]); sa2[b] = sin(y[5]);
        ca3[b] = cos(y[6]); sa3[b] = sin(y[6]);
        kk[b] = L2[b] * L2[b] - L3[b] * L3[b]; h3[b] = 0.5 / L3[b]; iL2[b] = 1.0 / L2[b];
        bad[b] = 0;
        for (int j = 0; j < 12; j++) acc[j][b] = 0.0;
    }
    for (long i = 0; i < m; i++) {
        const double c1 = c1v[i], s1 = s1v[i];
#pragma GCC ivdep
        for (int b = 0; b < BLOCK; b++) {
            const double Dx = L4[b] - L1[b] * c1, Dy = -L1[b] * s1;
            const double rho2 = Dx * Dx + Dy * Dy;
            const double K = (kk[b] - rho2) * h3[b];
            const double disc = rho2 - K * K;
            bad[b] |= !(disc > 0.0);
            const double S = sqrt(disc > 0.0 ? disc : 0.0), ir = 1.0 / rho2;
            const double c3 = (Dx * K - Dy * S) * ir, s3 = (Dy * K + Dx * S) * ir;
            const double c2 = (Dx + L3[b] * c3) * iL2[b], s2 = (Dy + L3[b] * s3) * iL2[b];
            const double a11 = -L2[b] * s2, a12 = L3[b] * s3, a21 = L2[b] * c2, a22 = -L3[b] * c3;
            const double idet = 1.0 / (a11 * a22 - a12 * a21);
            double b1 = L1[b] * w1 * s1, b2 = -L1[b] * w1 * c1;
            const double w2 = (b1 * a22 - a12 * b2) * idet, w3 = (a11 * b2 - a21 * b1) * idet;
            const double w2s = w2 * w2, w3s = w3 * w3;
            b1 = L1[b] * w1s * c1 + L2[b] * w2s * c2 - L3[b] * w3s * c3;
            b2 = L1[b] * w1s * s1 + L2[b] * w2s * s2 - L3[b] * w3s * s3;
            const double e2 = (b1 * a22 - a12 * b2) * idet, e3 = (a11 * b2 - a21 * b1) * idet;
            const double r1x = d1[b] * (c1 * ca1[b] - s1 * sa1[b]), r1y = d1[b] * (s1 * ca1[b] + c1 * sa1[b]);
            const double r2x = d2[b] * (c2 * ca2[b] - s2 * sa2[b]), r2y = d2[b] * (s2 * ca2[b] + c2 * sa2[b]);
            const double r3x = d3[b] * (c3 * ca3[b] - s3 * sa3[b]), r3y = d3[b] * (s3 * ca3[b] + c3 * sa3[b]);
            const double o2x = L1[b] * c1, o2y = L1[b] * s1;
            const double a1x = -w1s * r1x, a1y = -w1s * r1y;
            const double a2x = -w1s * o2x - e2 * r2y - w2s * r2x;
            const double a2y = -w1s * o2y + e2 * r2x - w2s * r2y;
            const double a3x = -e3 * r3y - w3s * r3x, a3y = e3 * r3x - w3s * r3y;
            const double A2 = J2[b] * e2 + m2[b] * (r2x * (a2y + g) - r2y * a2x);
            const double A3 = J3[b] * e3 + m3[b] * (r3x * (a3y + g) - r3y * a3x);
            const double X3 = (A2 * a22 - a21 * A3) * idet;
            const double Y3 = (a11 * A3 - a12 * A2) * idet;
            const double X2 = m2[b] * a2x - X3, Y2 = m2[b] * (a2y + g) - Y3;
            const double X4 = m3[b] * a3x + X3, Y4 = m3[b] * (a3y + g) + Y3;
            const double X1 = m1[b] * a1x + X2, Y1 = m1[b] * (a1y + g) + Y2;
            const double M1 = L1[b] * (c1 * Y2 - s1 * X2) + m1[b] * (r1x * (a1y + g) - r1y * a1x);
            const double p1x = m1[b] * a1x, p1y = m1[b] * a1y;
            const double p2x = m2[b] * a2x, p2y = m2[b] * a2y;
            const double p3x = m3[b] * a3x, p3y = m3[b] * a3y;
            const double Fx = -(p1x + p2x + p3x), Fy = -(p1y + p2y + p3y);
            const double C2x = o2x + r2x, C2y = o2y + r2y, C3x = L4[b] + r3x, C3y = r3y;
            const double Msh = -(J2[b] * e2 + J3[b] * e3 + (r1x * p1y - r1y * p1x)
                                 + (C2x * p2y - C2y * p2x) + (C3x * p3y - C3y * p3x));
            acc[0][b] += X1 * X1;  acc[1][b] += Y1 * Y1;
            acc[2][b] += X2 * X2;  acc[3][b] += Y2 * Y2;
            acc[4][b] += X3 * X3;  acc[5][b] += Y3 * Y3;
            acc[6][b] += X4 * X4;  acc[7][b] += Y4 * Y4;
            acc[8][b] += M1 * M1;  acc[9][b] += Fx * Fx;
            acc[10][b] += Fy * Fy; acc[11][b] += Msh * Msh;
        }
    }
    const double scale = 1.0 / (double)(m - 1);
    for (int b = 0; b < nb; b++)
        for (int j = 0; j < 12; j++)
            out[12 * b + j] = (ok[b] && !bad[b]) ? sqrt(acc[j][b]) * scale : INFINITY;
}

/* X (n, 16) row-major -> out (n, 12); c1, s1 (m,): cos, sin of the crank angle. */
void fourbar_objectives(const double *X, long n, const double *c1, const double *s1,
                        long m, double omega, double g, double *out)
{
    for (long k = 0; k < n; k += BLOCK) {
        int nb = (n - k) < BLOCK ? (int)(n - k) : BLOCK;
        block(X + 16 * k, nb, c1, s1, m, omega, g, out + 12 * k);
    }
}
