/* lti.c - continuous transfer functions, state-space realisations and their exact
 * discretisation; see occusim/neuro.h.
 *
 * Choices the header leaves open, made here:
 *  - realisation of a transfer function: controllable canonical form (companion matrix),
 *    then balanced by a diagonal similarity with power-of-2 entries (Parlett and Reinsch
 *    1969, as in LAPACK dgebal without permutations): exact in binary, so the transfer
 *    function is unchanged, and the spread of the entries shrinks;
 *  - matrix exponential: balancing, then scaling and squaring with the diagonal Pade
 *    approximant of degree 8 (Golub and Van Loan, Matrix Computations, alg. 11.3.1), the
 *    scaled matrix having infinity norm <= 1/2: truncation error below 1e-22 relative,
 *    far under rounding;
 *  - ZOH:  expm([[A h, B h], [0, 0]]) = [[Phi, Gamma0], [0, 1]];
 *    FOH:  expm([[A h, B h, 0], [0, 0, 1], [0, 0, 0]]) = [[Phi, Gamma0, Gamma1], ...], so that
 *          for u linear over [t_k, t_k+1], x(t_k+1) = Phi x_k + (Gamma0 - Gamma1) u_k + Gamma1 u_k+1;
 *    Tustin: (I - A/a) x_k+1 = (I + A/a) x_k + B (u_k + u_k+1) / a, a = 2/h, or
 *          a = w0 / tan(w0 h / 2) when pre-warped at w0.
 *    FOH and Tustin use u_k+1; the state xi_k = x_k - G u_k (G = Gamma1, or (I - A/a)^-1 B / a)
 *    turns them into the causal form xi_k+1 = Ad xi_k + Bd u_k, y_k = C xi_k + (D + C G) u_k
 *    with Bd = Phi G + Gamma0 - G (FOH) or (Ad + I) G (Tustin);
 *  - the equilibrium per unit input is x = -A^-1 B, solved once (LU, partial pivoting); A is
 *    treated as singular when a pivot is below 1e-13 times its largest entry.
 *  - frequency responses: complex LU solve of (s I - A) x = B.
 */
#include "occusim/neuro.h"
#include "util/errf.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NEURO_PI 3.14159265358979323846

enum { MAXN = OCC_SS_MAX_STATES, MAXA = OCC_SS_MAX_STATES + 2 /* augmented FOH matrix */ };

/* ---- small dense real linear algebra (row-major, packed n x n) ---- */

static void mat_identity(int n, double *M)
{
    memset(M, 0, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n; i++) M[i * n + i] = 1.0;
}

static void mat_mul(int n, const double *A, const double *B, double *C)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int k = 0; k < n; k++) s += A[i * n + k] * B[k * n + j];
            C[i * n + j] = s;
        }
}

static double mat_norm_inf(int n, const double *A)
{
    double best = 0.0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++) s += fabs(A[i * n + j]);
        if (s > best) best = s;
    }
    return best;
}

/* In-place LU with partial pivoting. Returns -1 if a pivot is <= tiny. */
static int lu_factor(int n, double *A, int *piv, double tiny)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
        piv[k] = p;
        if (!(fabs(A[p * n + k]) > tiny)) return -1;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            double l = A[i * n + k] /= A[k * n + k];
            for (int j = k + 1; j < n; j++) A[i * n + j] -= l * A[k * n + j];
        }
    }
    return 0;
}

static void lu_solve(int n, const double *LU, const int *piv, double *b)
{
    for (int k = 0; k < n; k++) {
        double t = b[piv[k]];
        b[piv[k]] = b[k];
        b[k] = t;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) b[i] -= LU[i * n + j] * b[j];
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++) b[i] -= LU[i * n + j] * b[j];
        b[i] /= LU[i * n + i];
    }
}

/* X = A^-1 B for square B (columns solved one by one). */
static int solve_matrix(int n, const double *A, const double *B, double *X)
{
    double LU[MAXA * MAXA], col[MAXA];
    int piv[MAXA];
    memcpy(LU, A, sizeof(double) * (size_t)(n * n));
    if (lu_factor(n, LU, piv, 0.0)) return -1;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++) col[i] = B[i * n + j];
        lu_solve(n, LU, piv, col);
        for (int i = 0; i < n; i++) X[i * n + j] = col[i];
    }
    return 0;
}

/* Parlett-Reinsch balancing, radix 2: M <- D^-1 M D, d the diagonal of D (exact in binary). */
static void balance(int n, double *M, double *d)
{
    for (int i = 0; i < n; i++) d[i] = 1.0;
    for (int sweep = 0, done = 0; !done && sweep < 100; sweep++) {
        done = 1;
        for (int i = 0; i < n; i++) {
            double c = 0.0, r = 0.0;
            for (int j = 0; j < n; j++)
                if (j != i) {
                    c += fabs(M[j * n + i]);
                    r += fabs(M[i * n + j]);
                }
            if (c == 0.0 || r == 0.0) continue;
            double g = r / 2.0, f = 1.0, s = c + r;
            while (c < g) { f *= 2.0; c *= 4.0; }
            g = r * 2.0;
            while (c > g) { f /= 2.0; c /= 4.0; }
            if ((c + r) / f < 0.95 * s) {
                done = 0;
                d[i] *= f;
                for (int j = 0; j < n; j++) M[i * n + j] /= f;
                for (int j = 0; j < n; j++) M[j * n + i] *= f;
            }
        }
    }
}

/* E = exp(M), n <= MAXA: balance, scale to norm <= 1/2, Pade(8, 8), square back, unbalance. */
static int expm(int n, const double *M_in, double *E)
{
    enum { Q = 8 };
    double M[MAXA * MAXA], d[MAXA], X[MAXA * MAXA], T[MAXA * MAXA], N[MAXA * MAXA], Dn[MAXA * MAXA];
    memcpy(M, M_in, sizeof(double) * (size_t)(n * n));
    balance(n, M, d);
    int squarings = 0;
    double norm = mat_norm_inf(n, M);
    if (!isfinite(norm)) return -1;
    while (norm > 0.5) { norm /= 2.0; squarings++; }
    for (int i = 0; i < n * n; i++) M[i] = ldexp(M[i], -squarings);
    /* N = sum c_k M^k, Dn = sum (-1)^k c_k M^k */
    mat_identity(n, N);
    mat_identity(n, Dn);
    memcpy(X, M, sizeof(double) * (size_t)(n * n));
    double c = 1.0;
    for (int k = 1; k <= Q; k++) {
        c *= (double)(Q - k + 1) / (double)(k * (2 * Q - k + 1));
        if (k > 1) {
            mat_mul(n, M, X, T);
            memcpy(X, T, sizeof(double) * (size_t)(n * n));
        }
        for (int i = 0; i < n * n; i++) {
            N[i] += c * X[i];
            Dn[i] += (k % 2 ? -c : c) * X[i];
        }
    }
    if (solve_matrix(n, Dn, N, E)) return -1;
    for (int s = 0; s < squarings; s++) {
        mat_mul(n, E, E, T);
        memcpy(E, T, sizeof(double) * (size_t)(n * n));
    }
    /* exp(M_in) = D exp(D^-1 M_in D) D^-1 */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) E[i * n + j] *= d[i] / d[j];
    return 0;
}

/* ---- complex resolvent: C (s I - A)^-1 B + D ---- */

static double complex resolvent(int n, const double *A, const double *B, const double *C, double D,
                                double complex s)
{
    double complex M[MAXN * MAXN], x[MAXN];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i * n + j] = -A[i * n + j];
        M[i * n + i] += s;
        x[i] = B[i];
    }
    /* Gaussian elimination with partial pivoting on [M | x] */
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (cabs(M[i * n + k]) > cabs(M[p * n + k])) p = i;
        if (p != k) {
            for (int j = 0; j < n; j++) {
                double complex t = M[k * n + j];
                M[k * n + j] = M[p * n + j];
                M[p * n + j] = t;
            }
            double complex t = x[k];
            x[k] = x[p];
            x[p] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double complex l = M[i * n + k] / M[k * n + k];
            for (int j = k + 1; j < n; j++) M[i * n + j] -= l * M[k * n + j];
            x[i] -= l * x[k];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++) x[i] -= M[i * n + j] * x[j];
        x[i] /= M[i * n + i];
    }
    double complex y = D;
    for (int i = 0; i < n; i++) y += C[i] * x[i];
    return y;
}

/* ---- continuous realisations ---- */

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Balance A of a realisation, carrying B and C along (same transfer function). */
static void ss_balance(occ_ss *sys)
{
    double d[MAXN];
    int n = sys->n;
    balance(n, sys->A, d);
    for (int i = 0; i < n; i++) {
        sys->B[i] /= d[i];
        sys->C[i] *= d[i];
    }
}

int occ_ss_from_tf(const occ_tf *tf, occ_ss *out, char *err, size_t errlen)
{
    int nd = tf->num_degree, n = tf->den_degree;
    if (n < 0 || n > OCC_TF_MAX_DEGREE)
        return occ_errf(err, errlen, -1, "transfer function: denominator degree %d outside 0..%d", n,
                    OCC_TF_MAX_DEGREE);
    if (nd < 0 || nd > n)
        return occ_errf(err, errlen, -1, "transfer function: numerator degree %d outside 0..%d (must be proper)",
                    nd, n);
    if (!all_finite(tf->num, nd + 1) || !all_finite(tf->den, n + 1))
        return occ_errf(err, errlen, -1, "transfer function: coefficient not finite");
    if (tf->den[n] == 0.0)
        return occ_errf(err, errlen, -1, "transfer function: leading denominator coefficient is 0");
    memset(out, 0, sizeof(*out));
    out->n = n;
    double a[OCC_TF_MAX_DEGREE + 1], b[OCC_TF_MAX_DEGREE + 1];
    for (int i = 0; i <= n; i++) {
        a[i] = tf->den[i] / tf->den[n];
        b[i] = i <= nd ? tf->num[i] / tf->den[n] : 0.0;
    }
    if (!all_finite(a, n + 1) || !all_finite(b, n + 1))
        return occ_errf(err, errlen, -1, "transfer function: coefficients overflow when normalised by den[%d]", n);
    out->D = b[n];
    /* x_i' = x_i+1, x_n' = -sum a_j x_j + u, y = sum (b_j - a_j D) x_j + D u */
    for (int i = 0; i + 1 < n; i++) out->A[i * n + i + 1] = 1.0;
    for (int j = 0; j < n; j++) {
        out->A[(n - 1) * n + j] = -a[j];
        out->C[j] = b[j] - a[j] * out->D;
    }
    if (n > 0) out->B[n - 1] = 1.0;
    ss_balance(out);
    return 0;
}

occ_ss occ_ss_gain(double k)
{
    occ_ss g;
    memset(&g, 0, sizeof(g));
    g.D = k;
    return g;
}

/* Copy an n x n block into an N x N matrix at (r, c). */
static void put_block(double *dst, int N, int r, int c, const double *src, int n)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) dst[(r + i) * N + c + j] = src[i * n + j];
}

int occ_ss_series(const occ_ss *first, const occ_ss *second, occ_ss *out, char *err, size_t errlen)
{
    int n1 = first->n, n2 = second->n, n = n1 + n2;
    if (n > OCC_SS_MAX_STATES)
        return occ_errf(err, errlen, -1, "series: %d states exceed the maximum %d", n, OCC_SS_MAX_STATES);
    occ_ss r;
    memset(&r, 0, sizeof(r));
    r.n = n;
    /* [[A1, 0], [B2 C1, A2]], [B1; B2 D1], [D2 C1, C2], D2 D1 */
    put_block(r.A, n, 0, 0, first->A, n1);
    put_block(r.A, n, n1, n1, second->A, n2);
    for (int i = 0; i < n2; i++)
        for (int j = 0; j < n1; j++) r.A[(n1 + i) * n + j] = second->B[i] * first->C[j];
    for (int i = 0; i < n1; i++) {
        r.B[i] = first->B[i];
        r.C[i] = second->D * first->C[i];
    }
    for (int i = 0; i < n2; i++) {
        r.B[n1 + i] = second->B[i] * first->D;
        r.C[n1 + i] = second->C[i];
    }
    r.D = second->D * first->D;
    *out = r;
    return 0;
}

int occ_ss_parallel(const occ_ss *a, const occ_ss *b, occ_ss *out, char *err, size_t errlen)
{
    int n1 = a->n, n2 = b->n, n = n1 + n2;
    if (n > OCC_SS_MAX_STATES)
        return occ_errf(err, errlen, -1, "parallel: %d states exceed the maximum %d", n, OCC_SS_MAX_STATES);
    occ_ss r;
    memset(&r, 0, sizeof(r));
    r.n = n;
    put_block(r.A, n, 0, 0, a->A, n1);
    put_block(r.A, n, n1, n1, b->A, n2);
    for (int i = 0; i < n1; i++) {
        r.B[i] = a->B[i];
        r.C[i] = a->C[i];
    }
    for (int i = 0; i < n2; i++) {
        r.B[n1 + i] = b->B[i];
        r.C[n1 + i] = b->C[i];
    }
    r.D = a->D + b->D;
    *out = r;
    return 0;
}

void occ_ss_scale(occ_ss *sys, double k)
{
    for (int i = 0; i < sys->n; i++) sys->C[i] *= k;
    sys->D *= k;
}

void occ_ss_eval(const occ_ss *sys, double s_re, double s_im, double out[2])
{
    double complex h = resolvent(sys->n, sys->A, sys->B, sys->C, sys->D, CMPLX(s_re, s_im));
    out[0] = creal(h);
    out[1] = cimag(h);
}

/* ---- discretisation ---- */

occ_lti_def occ_lti_def_default(void)
{
    occ_lti_def d;
    d.method = OCC_LTI_FOH;
    d.step = 0.0;
    d.prewarp_hz = 0.0;
    return d;
}

/* ZOH/FOH from the exponential of the augmented matrix. */
static int disc_hold(occ_lti *o, const occ_ss *sys, double h, int foh)
{
    int n = sys->n, m = n + (foh ? 2 : 1);
    double M[MAXA * MAXA], E[MAXA * MAXA];
    memset(M, 0, sizeof(M));
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i * m + j] = sys->A[i * n + j] * h;
        M[i * m + n] = sys->B[i] * h;
    }
    if (foh) M[n * m + n + 1] = 1.0;
    if (expm(m, M, E)) return -1;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) o->Ad[i * n + j] = E[i * m + j];
    for (int i = 0; i < n; i++) {
        double g0 = E[i * m + n], g1 = foh ? E[i * m + n + 1] : 0.0;
        double pg = 0.0;
        for (int j = 0; j < n; j++) pg += E[i * m + j] * (foh ? E[j * m + n + 1] : 0.0);
        o->G[i] = g1;
        o->Bd[i] = pg + g0 - g1;
    }
    return 0;
}

/* Tustin: Ad = (I - A/a)^-1 (I + A/a), G = (I - A/a)^-1 B / a, Bd = (Ad + I) G. */
static int disc_tustin(occ_lti *o, const occ_ss *sys, double a)
{
    int n = sys->n;
    double L[MAXN * MAXN], R[MAXN * MAXN], LU[MAXN * MAXN];
    int piv[MAXN];
    for (int i = 0; i < n * n; i++) {
        L[i] = -sys->A[i] / a;
        R[i] = sys->A[i] / a;
    }
    for (int i = 0; i < n; i++) {
        L[i * n + i] += 1.0;
        R[i * n + i] += 1.0;
    }
    if (n > 0 && solve_matrix(n, L, R, o->Ad)) return -1;
    memcpy(LU, L, sizeof(double) * (size_t)(n * n));
    if (n > 0 && lu_factor(n, LU, piv, 0.0)) return -1;
    for (int i = 0; i < n; i++) o->G[i] = sys->B[i] / a;
    if (n > 0) lu_solve(n, LU, piv, o->G);
    for (int i = 0; i < n; i++) {
        double s = o->G[i];
        for (int j = 0; j < n; j++) s += o->Ad[i * n + j] * o->G[j];
        o->Bd[i] = s;
    }
    return 0;
}

/* x_eq = -A^-1 B, if A is invertible. */
static void equilibrium(occ_lti *o, const occ_ss *sys)
{
    int n = sys->n, piv[MAXN];
    double LU[MAXN * MAXN], amax = 0.0;
    memcpy(LU, sys->A, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n * n; i++) amax = fmax(amax, fabs(LU[i]));
    o->has_equilibrium = n == 0 || lu_factor(n, LU, piv, 1e-13 * amax) == 0;
    if (!o->has_equilibrium || n == 0) return;
    for (int i = 0; i < n; i++) o->x_eq[i] = -sys->B[i];
    lu_solve(n, LU, piv, o->x_eq);
}

int occ_lti_init(occ_lti *out, const occ_ss *sys, const occ_lti_def *def, char *err, size_t errlen)
{
    double h = def->step;
    int n = sys->n;
    if (!(h > 0.0) || !isfinite(h)) return occ_errf(err, errlen, -1, "lti: step %g must be > 0", h);
    if (n < 0 || n > OCC_SS_MAX_STATES) return occ_errf(err, errlen, -1, "lti: %d states outside 0..%d", n, MAXN);
    if (!all_finite(sys->A, n * n) || !all_finite(sys->B, n) || !all_finite(sys->C, n) || !isfinite(sys->D))
        return occ_errf(err, errlen, -1, "lti: realisation not finite");
    memset(out, 0, sizeof(*out));
    out->n = n;
    out->method = def->method;
    out->step = h;
    int rc;
    if (def->method == OCC_LTI_ZOH || def->method == OCC_LTI_FOH) {
        rc = disc_hold(out, sys, h, def->method == OCC_LTI_FOH);
    } else if (def->method == OCC_LTI_TUSTIN) {
        double f0 = def->prewarp_hz, a = 2.0 / h;
        if (f0 != 0.0) {
            if (!(f0 > 0.0 && f0 < 0.5 / h))
                return occ_errf(err, errlen, -1, "lti: pre-warp frequency %g Hz outside (0, %g)", f0, 0.5 / h);
            double w0 = 2.0 * NEURO_PI * f0;
            a = w0 / tan(w0 * h / 2.0);
        }
        rc = disc_tustin(out, sys, a);
        if (rc) return occ_errf(err, errlen, -1, "lti: Tustin: I - A/a singular (a pole at s = %g)", a);
    } else {
        return occ_errf(err, errlen, -1, "lti: unknown method %d", (int)def->method);
    }
    if (rc) return occ_errf(err, errlen, -1, "lti: matrix exponential failed");
    memcpy(out->Cd, sys->C, sizeof(double) * (size_t)n);
    out->Dd = sys->D;
    for (int i = 0; i < n; i++) out->Dd += sys->C[i] * out->G[i];
    equilibrium(out, sys);
    if (!all_finite(out->Ad, n * n) || !all_finite(out->Bd, n) || !isfinite(out->Dd))
        return occ_errf(err, errlen, -1, "lti: discretisation not finite");
    return 0;
}

void occ_lti_zero(const occ_lti *lti, occ_lti_state *s)
{
    memset(s, 0, sizeof(*s));
}

int occ_lti_settle(const occ_lti *lti, occ_lti_state *s, double u0, char *err, size_t errlen)
{
    memset(s, 0, sizeof(*s));
    if (!lti->has_equilibrium) return occ_errf(err, errlen, -1, "lti: no equilibrium (the block integrates)");
    /* xi = x - G u at the continuous equilibrium */
    for (int i = 0; i < lti->n; i++) s->x[i] = (lti->x_eq[i] - lti->G[i]) * u0;
    return 0;
}

double occ_lti_step(const occ_lti *lti, occ_lti_state *s, double u)
{
    int n = lti->n;
    double y = lti->Dd * u, next[MAXN];
    for (int i = 0; i < n; i++) y += lti->Cd[i] * s->x[i];
    for (int i = 0; i < n; i++) {
        double v = lti->Bd[i] * u;
        const double *row = lti->Ad + i * n;
        for (int j = 0; j < n; j++) v += row[j] * s->x[j];
        next[i] = v;
    }
    memcpy(s->x, next, sizeof(double) * (size_t)n);
    return y;
}

void occ_lti_response(const occ_lti *lti, double f_hz, double out[2])
{
    double th = 2.0 * NEURO_PI * f_hz * lti->step;
    double complex h = resolvent(lti->n, lti->Ad, lti->Bd, lti->Cd, lti->Dd, CMPLX(cos(th), sin(th)));
    out[0] = creal(h);
    out[1] = cimag(h);
}
