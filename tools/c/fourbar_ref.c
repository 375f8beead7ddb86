/* Hand-written closed-form Newton-Euler evaluator of the four-bar's objectives.
 *
 * Written by hand for tools/bench_evaluator.py (not generated): the practical speed
 * limit of the computation on this machine, compiled with gcc -O3 -march=native.
 *
 * Conventions of docs/conventions.md: SI units, O1 = (0, 0), O4 = (L4, 0),
 * absolute angles, crank at constant speed omega (th1'' = 0), O3 on the left of
 * O2 -> O4.  Design rows: L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3.
 * Output rows: F_j = sqrt(sum_i f_j(t_i)^2) / (m - 1) for
 * X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 F_shx F_shy M_sh; a row of inf when the
 * design is not physical or cannot be assembled at some sample.
 *
 * Per sample:
 *   positions   circle intersection: D = O4 - O2, D.e3 = K, e3 = (K D + S D_perp)/|D|^2,
 *               e2 = (D + L3 e3)/L2;
 *   rates       the once / twice differentiated loop closure, 2x2 systems with the
 *               matrix [[-L2 s2, L3 s3], [L2 c2, -L3 c3]];
 *   O3 force    moment of link 2 about O2 and of link 3 about O4 (2x2 system);
 *   the rest    Newton's law on links 2, 3 and 1, moment of link 1 about O1 for M1;
 *   shaking     F_sh = -sum m_p a_Cp, M_sh = -sum (J_p e_p + r_Cp x m_p a_Cp), about O1.
 */
#include <math.h>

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

static void row(const double *x, const double *c1v, const double *s1v, long m,
                double w1, double g, double *out)
{
    if (!physical(x)) {
        for (int j = 0; j < 12; j++) out[j] = INFINITY;
        return;
    }
    const double L1 = x[0], L2 = x[1], L3 = x[2], L4 = x[3];
    const double m1 = x[7], m2 = x[8], m3 = x[9];
    const double J1 = x[10], J2 = x[11], J3 = x[12];
    const double d1 = x[13], d2 = x[14], d3 = x[15];
    const double ca1 = cos(x[4]), sa1 = sin(x[4]);
    const double ca2 = cos(x[5]), sa2 = sin(x[5]);
    const double ca3 = cos(x[6]), sa3 = sin(x[6]);
    const double w1s = w1 * w1;
    const double kk = L2 * L2 - L3 * L3, h3 = 0.5 / L3, iL2 = 1.0 / L2;
    double acc[12] = {0};
    (void)J1;

    for (long i = 0; i < m; i++) {
        const double c1 = c1v[i], s1 = s1v[i];
        /* positions */
        const double Dx = L4 - L1 * c1, Dy = -L1 * s1;
        const double rho2 = Dx * Dx + Dy * Dy;
        const double K = (kk - rho2) * h3;
        const double disc = rho2 - K * K;
        if (!(disc > 0.0)) {
            for (int j = 0; j < 12; j++) out[j] = INFINITY;
            return;
        }
        const double S = sqrt(disc), ir = 1.0 / rho2;
        const double c3 = (Dx * K - Dy * S) * ir, s3 = (Dy * K + Dx * S) * ir;
        const double c2 = (Dx + L3 * c3) * iL2, s2 = (Dy + L3 * s3) * iL2;
        /* rates: [-L2 s2, L3 s3; L2 c2, -L3 c3] [u2; u3] = b */
        const double a11 = -L2 * s2, a12 = L3 * s3, a21 = L2 * c2, a22 = -L3 * c3;
        const double idet = 1.0 / (a11 * a22 - a12 * a21);
        double b1 = L1 * w1 * s1, b2 = -L1 * w1 * c1;
        const double w2 = (b1 * a22 - a12 * b2) * idet, w3 = (a11 * b2 - a21 * b1) * idet;
        const double w2s = w2 * w2, w3s = w3 * w3;
        b1 = L1 * w1s * c1 + L2 * w2s * c2 - L3 * w3s * c3;
        b2 = L1 * w1s * s1 + L2 * w2s * s2 - L3 * w3s * s3;
        const double e2 = (b1 * a22 - a12 * b2) * idet, e3 = (a11 * b2 - a21 * b1) * idet;
        /* mass centres relative to their base joints, and their accelerations */
        const double r1x = d1 * (c1 * ca1 - s1 * sa1), r1y = d1 * (s1 * ca1 + c1 * sa1);
        const double r2x = d2 * (c2 * ca2 - s2 * sa2), r2y = d2 * (s2 * ca2 + c2 * sa2);
        const double r3x = d3 * (c3 * ca3 - s3 * sa3), r3y = d3 * (s3 * ca3 + c3 * sa3);
        const double o2x = L1 * c1, o2y = L1 * s1;
        const double a1x = -w1s * r1x, a1y = -w1s * r1y;
        const double a2x = -w1s * o2x - e2 * r2y - w2s * r2x;
        const double a2y = -w1s * o2y + e2 * r2x - w2s * r2y;
        const double a3x = -e3 * r3y - w3s * r3x, a3y = e3 * r3x - w3s * r3y;
        /* O3 force F3 (link 3 on link 2) from the moment equations:
         *   link 2 about O2:  L2 (c2 Y3 - s2 X3) = A2,
         *   link 3 about O4: -L3 (c3 Y3 - s3 X3) = A3. */
        const double A2 = J2 * e2 + m2 * (r2x * (a2y + g) - r2y * a2x);
        const double A3 = J3 * e3 + m3 * (r3x * (a3y + g) - r3y * a3x);
        /* [-L2 s2, L2 c2; L3 s3, -L3 c3] [X3; Y3] = [A2; A3]: the same determinant */
        const double X3 = (A2 * a22 - a21 * A3) * idet;
        const double Y3 = (a11 * A3 - a12 * A2) * idet;
        /* Newton on each link */
        const double X2 = m2 * a2x - X3, Y2 = m2 * (a2y + g) - Y3;
        const double X4 = m3 * a3x + X3, Y4 = m3 * (a3y + g) + Y3;
        const double X1 = m1 * a1x + X2, Y1 = m1 * (a1y + g) + Y2;
        const double M1 = L1 * (c1 * Y2 - s1 * X2) + m1 * (r1x * (a1y + g) - r1y * a1x);
        /* shaking force and moment about O1, gravity excluded */
        const double p1x = m1 * a1x, p1y = m1 * a1y;
        const double p2x = m2 * a2x, p2y = m2 * a2y;
        const double p3x = m3 * a3x, p3y = m3 * a3y;
        const double Fx = -(p1x + p2x + p3x), Fy = -(p1y + p2y + p3y);
        const double C2x = o2x + r2x, C2y = o2y + r2y, C3x = L4 + r3x, C3y = r3y;
        const double Msh = -(J2 * e2 + J3 * e3 + (r1x * p1y - r1y * p1x)
                             + (C2x * p2y - C2y * p2x) + (C3x * p3y - C3y * p3x));
        acc[0] += X1 * X1;  acc[1] += Y1 * Y1;
        acc[2] += X2 * X2;  acc[3] += Y2 * Y2;
        acc[4] += X3 * X3;  acc[5] += Y3 * Y3;
        acc[6] += X4 * X4;  acc[7] += Y4 * Y4;
        acc[8] += M1 * M1;  acc[9] += Fx * Fx;
        acc[10] += Fy * Fy; acc[11] += Msh * Msh;
    }
    const double scale = 1.0 / (double)(m - 1);
    for (int j = 0; j < 12; j++) out[j] = sqrt(acc[j]) * scale;
}

/* X (n, 16) row-major -> out (n, 12); c1, s1 (m,): cos, sin of the crank angle. */
void fourbar_objectives(const double *X, long n, const double *c1, const double *s1,
                        long m, double omega, double g, double *out)
{
    for (long k = 0; k < n; k++)
        row(X + 16 * k, c1, s1, m, omega, g, out + 12 * k);
}
