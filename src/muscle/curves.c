/* curves.c - the Millard 2012 curve family as quintic Bezier splines; see muscle.h.
 *
 * Construction follows OpenSim's SmoothSegmentedFunctionFactory and
 * SegmentedQuinticBezierToolkit (opensim-core, Millard); the formulas are restated in
 * docs/muscles.md. Evaluation differs from OpenSim in two ways. The exact path
 * (occ_curve_eval_exact) inverts x(u) by Newton safeguarded by bisection on [0, 1], which
 * converges to the same root as OpenSim's spline-seeded Newton (x(u) is monotone on every
 * segment). The fast path (occ_curve_eval, the one the muscle uses) replaces that iterative
 * solve, 50-120 ns, by a table look-up and one polynomial, 13-17 ns: see "fast evaluation"
 * below and docs/muscles.md 1.1. */
#include "occusim/muscle.h"
#include "util/errf.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- Bezier basics ---- */

/* Quintic Bernstein form of one coordinate at u. */
static double bez(const double p[6], double u)
{
    double t = 1.0 - u, u2 = u * u, t2 = t * t;
    return t2 * t2 * t * p[0] + 5.0 * u * t2 * t2 * p[1] + 10.0 * u2 * t2 * t * p[2]
         + 10.0 * u2 * u * t2 * p[3] + 5.0 * u2 * u2 * t * p[4] + u2 * u2 * u * p[5];
}

/* d/du of the same: 5 times the quartic Bernstein form of the control-point differences. */
static double bez_du(const double p[6], double u)
{
    double t = 1.0 - u, u2 = u * u, t2 = t * t;
    return 5.0 * (t2 * t2 * (p[1] - p[0]) + 4.0 * u * t2 * t * (p[2] - p[1])
                  + 6.0 * u2 * t2 * (p[3] - p[2]) + 4.0 * u2 * u * t * (p[4] - p[3])
                  + u2 * u2 * (p[5] - p[4]));
}

/* d2/du2: 20 times the cubic Bernstein form of the second differences (table verification). */
static double bez_du2(const double p[6], double u)
{
    double t = 1.0 - u;
    double d0 = p[2] - 2.0 * p[1] + p[0], d1 = p[3] - 2.0 * p[2] + p[1];
    double d2 = p[4] - 2.0 * p[3] + p[2], d3 = p[5] - 2.0 * p[4] + p[3];
    return 20.0 * (t * t * t * d0 + 3.0 * u * t * t * d1 + 3.0 * u * u * t * d2 + u * u * u * d3);
}

/* u in [0, 1] with x(u) = x on one segment. x(u) is non-decreasing (the control points are),
 * so Newton is kept inside a shrinking bracket and falls back to bisection. */
static double solve_u(const double px[6], double x)
{
    double lo = 0.0, hi = 1.0;
    double span = px[5] - px[0];
    double u = span > 0.0 ? (x - px[0]) / span : 0.5;
    double tol = 1e-15 * fmax(1.0, fabs(x));
    if (u < 0.0) u = 0.0;
    if (u > 1.0) u = 1.0;
    for (int it = 0; it < 100; it++) {
        double f = bez(px, u) - x;
        if (fabs(f) <= tol)
            return u;
        if (f < 0.0) lo = u; else hi = u;
        double d = bez_du(px, u);
        double un = d > 0.0 ? u - f / d : -1.0;
        if (!(un > lo && un < hi))
            un = 0.5 * (lo + hi);
        if (fabs(un - u) <= 1e-16)
            return un;
        u = un;
    }
    return u;
}

/* Segment holding x (x within the domain). */
static int find_segment(const occ_curve *c, double x)
{
    for (int s = 0; s < c->n_segments - 1; s++)
        if (x <= c->px[s][5])
            return s;
    return c->n_segments - 1;
}

/* The linear continuation outside [x_lo, x_hi]. */
static double extrapolate(const occ_curve *c, double x, double *dydx)
{
    int below = x < c->x_lo;
    double s = below ? c->slope_lo : c->slope_hi;
    if (dydx) *dydx = s;
    return below ? c->y_lo + s * (x - c->x_lo) : c->y_hi + s * (x - c->x_hi);
}

/* The exact evaluation on segment seg at x inside it. */
static double exact_in_segment(const occ_curve *c, int seg, double x, double *dydx, double *u_out)
{
    double u = solve_u(c->px[seg], x);
    if (dydx) {
        double dx = bez_du(c->px[seg], u);
        /* dx/du > 0 except where two control points coincide with the end point */
        *dydx = dx > 0.0 ? bez_du(c->py[seg], u) / dx : (u < 0.5 ? c->slope_lo : c->slope_hi);
    }
    if (u_out) *u_out = u;
    return bez(c->py[seg], u);
}

double occ_curve_eval_exact(const occ_curve *c, double x, double *dydx)
{
    if (!isfinite(x)) {
        if (dydx) *dydx = NAN;
        return NAN;
    }
    if (x < c->x_lo || x > c->x_hi)
        return extrapolate(c, x, dydx);
    return exact_in_segment(c, find_segment(c, x), x, dydx, NULL);
}

/* ---- integral, exact ---- */

/* 5-point Gauss-Legendre on [0, 1]: exact for y(u) x'(u), of degree 9. */
static const double GL_X[5] = {0.04691007703066800, 0.2307653449471585, 0.5,
                               0.7692346550528415, 0.9530899229693320};
static const double GL_W[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444,
                               0.2393143352496832, 0.1184634425280945};

/* Integral of y dx over u in [0, ub] of one segment. */
static double segment_integral(const occ_curve *c, int s, double ub)
{
    double sum = 0.0;
    for (int i = 0; i < 5; i++) {
        double u = GL_X[i] * ub;
        sum += GL_W[i] * bez(c->py[s], u) * bez_du(c->px[s], u);
    }
    return sum * ub;
}

/* The integral over the linear part below x_lo (x <= x_lo) or above x_hi (x >= x_hi). */
static double linear_area_below(const occ_curve *c, double x)
{
    double d = x - c->x_lo;
    return c->y_lo * d + 0.5 * c->slope_lo * d * d;
}

static double linear_area_above(const occ_curve *c, double x)
{
    double d = x - c->x_hi;
    return c->y_hi * d + 0.5 * c->slope_hi * d * d;
}

/* Integral from x_lo to x (any x, linear parts included), exact. */
static double integral_from_lo_exact(const occ_curve *c, double x)
{
    if (x <= c->x_lo)
        return linear_area_below(c, x);
    double xin = x < c->x_hi ? x : c->x_hi;
    int seg = find_segment(c, xin);
    double sum = 0.0;
    for (int s = 0; s < seg; s++)
        sum += segment_integral(c, s, 1.0);
    sum += segment_integral(c, seg, solve_u(c->px[seg], xin));
    if (x > c->x_hi)
        sum += linear_area_above(c, x);
    return sum;
}

double occ_curve_integral_exact(const occ_curve *c, double xa, double xb)
{
    if (!isfinite(xa) || !isfinite(xb))
        return NAN;
    return integral_from_lo_exact(c, xb) - integral_from_lo_exact(c, xa);
}

/* ---- fast evaluation ----
 *
 * Why: the exact path spends 50-120 ns in its Newton iterations (each a quintic and its
 * derivative in Bernstein form, inside a branchy bracket), and a muscle evaluates three or
 * four curves per call. The table replaces the iteration by one polynomial in x per piece:
 *
 *   locate: a uniform guide table over [x_lo, x_hi] gives the first piece that can hold x;
 *           one branch-free step and a rarely taken loop find the piece [x_i, x_{i+1});
 *   value:  y = sum a_k t^k, t = (x - xm) / hw in [-1, 1], degree 13, Estrin's scheme
 *           (4 levels of dependent operations instead of 13: the evaluation is latency-bound);
 *   slope:  the same polynomial's derivative; integral: its antiderivative.
 *
 * No division, no iteration, no branch on the data beyond the piece scan.
 *
 * Why these pieces: y(x) on a corner segment is analytic but the inverse map u(x) has branch
 * points (where x'(u) = 0 at complex u) close to the real axis, at the ends of the segment or,
 * for curviness near 1, in its middle; polynomials in x converge slowly near them. Pieces are
 * halvings in u (they crowd where x'(u) varies most) and each polynomial interpolates the
 * exact value and slope at 7 Chebyshev-Lobatto points of its piece (interior data: a much
 * smaller error constant than derivatives at the two ends only). With the OpenSim default
 * curves 14 to 40 pieces reach the construction target below; two-point Hermite data of
 * degree 11 needed about twice as many, and a cubic Hermite inverse map plus a third-order
 * Taylor correction as few but 1.4 times the time (eight quintics and a division; measured
 * alternatives in docs/muscles.md 1.1).
 *
 * The table (occ_curve_tabulate) starts from one piece per segment and halves, in u, the piece
 * with the largest verified error until every piece meets the construction target
 * (VERIFY_VALUE of the y range, VERIFY_SLOPE of the slope scale: 10 times tighter than the
 * documented bound) or the capacity is used; a piece still failing is marked exact. The
 * verification runs the runtime kernel at VERIFY_POINTS points per piece against the Bezier at
 * the same double x, so what is stored is what was checked. */

/* Construction target, relative to the y range and to max(1, max |slope|): 10 times below the
 * bound stated in muscle.h, so that the maximum between verification points is covered. */
#define VERIFY_VALUE 1e-13
#define VERIFY_SLOPE 1e-10
enum { VERIFY_POINTS = 32, NODES = 7, NCOEF = OCC_CURVE_DEGREE + 1 };

#define EXACT_TAG 0x80

/* The kernels are small and called from loops over a batch: always inlined (GCC and Clang),
 * else left to the compiler. */
#if defined(__GNUC__)
#define KERNEL static inline __attribute__((always_inline))
#else
#define KERNEL static inline
#endif

/* sum c(k) t^k, k = 0..13, by Estrin's scheme (for the antiderivative, c(k) = a_k / (k + 1):
 * the factors are applied as the coefficients are loaded, off the dependency chain on t) */
#define ESTRIN13(c, t, t2, t4, t8)                                                           \
    ((((c(0)) + (c(1)) * (t)) + (t2) * ((c(2)) + (c(3)) * (t)))                              \
     + (t4) * (((c(4)) + (c(5)) * (t)) + (t2) * ((c(6)) + (c(7)) * (t)))                     \
     + (t8) * ((((c(8)) + (c(9)) * (t)) + (t2) * ((c(10)) + (c(11)) * (t)))                  \
               + (t4) * ((c(12)) + (c(13)) * (t))))

/* One piece at x: value; slope (dydx not NULL); the antiderivative at t (antider not NULL;
 * the table's piece_area and the half-width make it the integral, see fast_in_domain).
 * The slope is differentiated through Estrin's tree itself: a node A + B s (s = t, t^2, t^4,
 * t^8) has derivative A' + B' s + B s' (s' = 1, 2t, 4t^3, 8t^7), so it reuses the value's
 * nodes and needs no scaled coefficients (29 operations instead of 36, and fewer registers
 * live). */
KERNEL double piece_kernel(const occ_curve_piece *p, double x, double *dydx, double *antider)
{
    const double *a = p->a;
    double t = (x - p->xm) * p->ihw, t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    double p0 = a[0] + a[1] * t, p1 = a[2] + a[3] * t, p2 = a[4] + a[5] * t;
    double p3 = a[6] + a[7] * t, p4 = a[8] + a[9] * t, p5 = a[10] + a[11] * t;
    double p6 = a[12] + a[13] * t;
    double q0 = p0 + t2 * p1, q1 = p2 + t2 * p3, q2 = p4 + t2 * p5;
    double r0 = q0 + t4 * q1, r1 = q2 + t4 * p6;
    if (dydx) {
        double s2 = 2.0 * t, t3 = t * t2, s4 = 4.0 * t3, s8 = 8.0 * (t3 * t4);
        double dq0 = (a[1] + a[3] * t2) + p1 * s2, dq1 = (a[5] + a[7] * t2) + p3 * s2;
        double dq2 = (a[9] + a[11] * t2) + p5 * s2;
        double dr0 = (dq0 + dq1 * t4) + q1 * s4, dr1 = (dq2 + a[13] * t4) + p6 * s4;
        *dydx = ((dr0 + dr1 * t8) + r1 * s8) * p->ihw;
    }
    if (antider) {
#define C_INT(k) (a[k] * (1.0 / ((k) + 1)))
        *antider = t * ESTRIN13(C_INT, t, t2, t4, t8);
#undef C_INT
    }
    return r0 + t8 * r1;
}

/* The kernel with value and slope only (the table verification and the single calls). */
KERNEL double piece_eval(const occ_curve_piece *p, double x, double *dydx)
{
    return piece_kernel(p, x, dydx, NULL);
}

/* The antiderivative sum a_k t^(k+1) / (k+1) at t (building the table). */
static double piece_antiderivative(const occ_curve_piece *p, double x)
{
    double A;
    piece_kernel(p, x, NULL, &A);
    return A;
}

/* Piece holding x, x in [x_lo, x_hi]. The guide entry of x's bucket is never past x's piece
 * (built with a margin, see build_guide), so only forward steps are needed; the sentinel
 * piece_start[n] = x_hi ends the scan. The first step is branch-free (a bucket holds at most
 * one piece start almost everywhere), further steps loop. A join belongs to the segment on its
 * left, as in find_segment. */
KERNEL int locate(const occ_curve *c, double x)
{
    int b = (int)((x - c->x_lo) * c->guide_scale);
    if (b > OCC_CURVE_GUIDE - 1)
        b = OCC_CURVE_GUIDE - 1;
    int i = c->guide[b];
    i += x > c->piece_start[i + 1];
    while (x > c->piece_start[i + 1])
        i++;
    return i;
}

/* A piece left to the exact path has no polynomial: its scale is NaN (marked in the piece
 * record itself, which the fast path loads anyway; piece_segment, read only then, gives its
 * segment). */
KERNEL int is_exact_piece(const occ_curve_piece *p) { return isnan(p->ihw); }

/* Half-width of piece i, as the table was built with it (the integral's scale). */
KERNEL double piece_halfwidth(const occ_curve *c, int i)
{
    return 0.5 * (c->piece_start[i + 1] - c->piece_start[i]);
}

/* Inside the domain, through the table; area (may be NULL): the integral from x_lo. */
static double fast_in_domain(const occ_curve *c, double x, double *dydx, double *area)
{
    int i = locate(c, x);
    if (is_exact_piece(&c->piece[i])) {
        int seg = c->piece_segment[i] & ~EXACT_TAG;
        double u, y = exact_in_segment(c, seg, x, dydx, &u);
        if (area)
            *area = c->segment_area[seg] + segment_integral(c, seg, u);
        return y;
    }
    if (!area)
        return piece_eval(&c->piece[i], x, dydx);
    double A, y = piece_kernel(&c->piece[i], x, dydx, &A);
    *area = c->piece_area[i] + piece_halfwidth(c, i) * A;
    return y;
}

double occ_curve_eval(const occ_curve *c, double x, double *dydx)
{
    if (!isfinite(x)) {
        if (dydx) *dydx = NAN;
        return NAN;
    }
    if (x < c->x_lo || x > c->x_hi)
        return extrapolate(c, x, dydx);
    if (c->n_pieces <= 0)
        return exact_in_segment(c, find_segment(c, x), x, dydx, NULL);
    return fast_in_domain(c, x, dydx, NULL);
}

/* Integral from x_lo to x through the table (any finite x); y, dydx may be NULL. */
static double integral_from_lo_fast(const occ_curve *c, double x, double *y, double *dydx)
{
    if (x < c->x_lo || x > c->x_hi) {
        double v = extrapolate(c, x, dydx);
        if (y) *y = v;
        return x < c->x_lo ? linear_area_below(c, x) : c->domain_area + linear_area_above(c, x);
    }
    double area, v = fast_in_domain(c, x, dydx, &area);
    if (y) *y = v;
    return area;
}

double occ_curve_eval_integral(const occ_curve *c, double x, double *dydx, double *integral)
{
    if (!isfinite(x)) {
        if (dydx) *dydx = NAN;
        if (integral) *integral = NAN;
        return NAN;
    }
    if (c->n_pieces <= 0) {
        if (integral) *integral = integral_from_lo_exact(c, x);
        return occ_curve_eval_exact(c, x, dydx);
    }
    double y, a = integral_from_lo_fast(c, x, &y, dydx);
    if (integral) *integral = a;
    return y;
}

double occ_curve_integral(const occ_curve *c, double xa, double xb)
{
    if (!isfinite(xa) || !isfinite(xb))
        return NAN;
    if (c->n_pieces <= 0)
        return integral_from_lo_exact(c, xb) - integral_from_lo_exact(c, xa);
    return integral_from_lo_fast(c, xb, NULL, NULL) - integral_from_lo_fast(c, xa, NULL, NULL);
}

/* Batches: each evaluation is one dependent chain (bucket, guide entry, piece start, piece
 * coefficients, then the polynomial), ~50 cycles of latency for ~60 operations. Issued one
 * call after another, the next chain's loads wait behind the previous polynomial; looking up
 * every piece first lets the CPU overlap the chains (the three curves of a rigid muscle in
 * about 35 ns instead of 50). The results are those of the single calls, bit for bit. */
void occ_curve_eval_batch(int n, const occ_curve *const c[], const double x[],
                          unsigned want_integral, occ_curve_value out[])
{
    int piece[OCC_CURVE_BATCH_MAX];
    if (n > OCC_CURVE_BATCH_MAX)
        n = OCC_CURVE_BATCH_MAX;
    for (int i = 0; i < n; i++) {
        const occ_curve *ci = c[i];
        double xi = x[i];
        int with = (want_integral >> i) & 1u;
        piece[i] = -1;
        out[i].integral = 0.0;
        if (ci->n_pieces > 0) {
            if (xi >= ci->x_lo && xi <= ci->x_hi) {
                int k = locate(ci, xi);
                if (!is_exact_piece(&ci->piece[k])) {
                    piece[i] = k;
                    continue;
                }
            } else if (isfinite(xi)) { /* the straight parts */
                out[i].y = extrapolate(ci, xi, &out[i].dydx);
                if (with)
                    out[i].integral = integral_from_lo_fast(ci, xi, NULL, NULL);
                continue;
            }
        }
        /* everything else (NaN, infinities, no table, an exact piece): as the single calls */
        out[i].y = occ_curve_eval_integral(ci, xi, &out[i].dydx, with ? &out[i].integral : NULL);
    }
    for (int i = 0; i < n; i++) {
        int k = piece[i];
        if (k < 0)
            continue;
        const occ_curve *ci = c[i];
        if ((want_integral >> i) & 1u) {
            double A;
            out[i].y = piece_kernel(&ci->piece[k], x[i], &out[i].dydx, &A);
            out[i].integral = ci->piece_area[k] + piece_halfwidth(ci, k) * A;
        } else {
            out[i].y = piece_eval(&ci->piece[k], x[i], &out[i].dydx);
        }
    }
}

/* ---- building the table ---- */

/* The Chebyshev-Lobatto points -cos(pi j / 6), j = 0..6, on [-1, 1]. */
static const double LOBATTO[NODES] = {-1.0, -0.86602540378443865, -0.5, 0.0, 0.5,
                                      0.86602540378443865, 1.0};

/* A point of segment s at parameter u as a double x, with y and dy/dx at that x (not at u):
 * x is made in the segment's own coordinate (x_start + x(u) - x_start, one rounding), and y,
 * y' are carried over that rounding delta by their Taylor terms. At u = 0 and 1 x is the
 * control point itself (joins and domain ends as the exact path sees them). Pieces that meet
 * at u get the same x and data: the table is C1 there up to the fit's rounding. (Pairing
 * bez(px, u), a few ulp off in x, with y(u) would put a near-rigid tendon's 1e5 slope times
 * that error into the data: 1e-11 in y.) */
static double node_point(const occ_curve *c, int s, double u, double *y, double *dydx)
{
    const double *px = c->px[s], *py = c->py[s];
    double q[6];
    for (int k = 0; k < 6; k++)
        q[k] = px[k] - px[0];
    double xi = u <= 0.0 ? 0.0 : u >= 1.0 ? q[5] : bez(q, u);
    double x = u <= 0.0 ? px[0] : u >= 1.0 ? px[5] : px[0] + xi, delta = (x - px[0]) - xi;
    double xu = bez_du(px, u), yu = bez_du(py, u), s1 = yu / xu;
    double s2 = (bez_du2(py, u) * xu - yu * bez_du2(px, u)) / (xu * xu * xu);
    if (y) *y = bez(py, u) + s1 * delta;
    if (dydx) *dydx = s1 + s2 * delta;
    return x;
}

static double node_x(const occ_curve *c, int s, double u) { return node_point(c, s, u, NULL, NULL); }

/* Solve the n x n system A c = b (A row-major with b as column n) by Gaussian elimination
 * with partial pivoting, then one step of iterative refinement (the confluent Vandermonde
 * matrix of the fit is moderately ill-conditioned; refinement brings the residual to
 * rounding). */
static void solve_dense(int n, double A[NCOEF][NCOEF + 1], double *x)
{
    double LU[NCOEF][NCOEF + 1], dx[NCOEF];
    int perm[NCOEF];
    for (int i = 0; i < n; i++) {
        memcpy(LU[i], A[i], sizeof(double) * (size_t)(n + 1));
        perm[i] = i;
    }
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(LU[i][k]) > fabs(LU[p][k]))
                p = i;
        if (p != k) {
            double tmp[NCOEF + 1];
            memcpy(tmp, LU[k], sizeof tmp);
            memcpy(LU[k], LU[p], sizeof tmp);
            memcpy(LU[p], tmp, sizeof tmp);
            int t = perm[k]; perm[k] = perm[p]; perm[p] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = LU[i][k] / LU[k][k];
            LU[i][k] = f; /* the multiplier, kept for the refinement solve */
            for (int j = k + 1; j < n; j++)
                LU[i][j] -= f * LU[k][j];
        }
    }
    /* forward/back substitution with the stored multipliers and permutation */
    for (int pass = 0; pass < 2; pass++) {
        double rhs[NCOEF];
        for (int i = 0; i < n; i++) {
            if (pass == 0) {
                rhs[i] = A[perm[i]][n];
            } else { /* the residual of the first solution */
                double s = A[perm[i]][n];
                for (int j = 0; j < n; j++)
                    s -= A[perm[i]][j] * x[j];
                rhs[i] = s;
            }
        }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < i; j++)
                rhs[i] -= LU[i][j] * rhs[j];
        for (int i = n - 1; i >= 0; i--) {
            double s = rhs[i];
            for (int j = i + 1; j < n; j++)
                s -= LU[i][j] * (pass == 0 ? x[j] : dx[j]);
            if (pass == 0) x[i] = s / LU[i][i]; else dx[i] = s / LU[i][i];
        }
    }
    for (int i = 0; i < n; i++)
        x[i] += dx[i];
}

/* u in [u0, u1] with x(u) = x, for the fit's data: Newton in the segment's own coordinate
 * (x - x_start, control points less x_start), kept in the bracket, to the last bit. The exact
 * path's solve_u stops at 1e-15 max(1, |x|) in x, which is plenty at the scale of a curve's
 * domain but not for a near-rigid tendon whose domain is 1e-6 wide at x = 1: its y' of 1e5
 * would carry that into the data as 1e-10 errors. */
static double solve_u_local(const double px[6], double u0, double u1, double x)
{
    double q[6], xi = x - px[0];
    for (int k = 0; k < 6; k++)
        q[k] = px[k] - px[0];
    double lo = u0, hi = u1, q0 = bez(q, u0), q1 = bez(q, u1);
    double u = q1 > q0 ? u0 + (u1 - u0) * (xi - q0) / (q1 - q0) : 0.5 * (u0 + u1);
    if (!(u > lo && u < hi))
        u = 0.5 * (lo + hi);
    for (int it = 0; it < 100; it++) {
        double f = bez(q, u) - xi;
        if (f == 0.0)
            return u;
        if (f < 0.0) lo = u; else hi = u;
        double d = bez_du(q, u), un = d > 0.0 ? u - f / d : -1.0;
        if (!(un > lo && un < hi))
            un = 0.5 * (lo + hi);
        if (un == u || hi - lo <= 2.0 * DBL_EPSILON * hi)
            return un;
        u = un;
    }
    return u;
}

/* The polynomial of segment s on [u0, u1]: value and slope (times the half-width, the slope
 * in t) at the Lobatto points of the piece's x range. Interior points are solved for u by
 * solve_u_local; the ends use u0, u1 themselves, so neighbouring pieces share their end
 * data exactly (C1 across pieces up to the fit's rounding). */
static void fit_piece(const occ_curve *c, int s, double u0, double u1, occ_curve_piece *p)
{
    const double *px = c->px[s], *py = c->py[s];
    double x0 = node_x(c, s, u0), x1 = node_x(c, s, u1), hw = 0.5 * (x1 - x0);
    p->xm = 0.5 * (x0 + x1);
    p->ihw = 2.0 / (x1 - x0);
    double A[NCOEF][NCOEF + 1]; /* 2 NODES = NCOEF equations */
    for (int j = 0; j < NODES; j++) {
        double x, y, dydx;
        if (j == 0 || j == NODES - 1) {
            x = node_point(c, s, j == 0 ? u0 : u1, &y, &dydx);
        } else { /* the Bezier at this very x */
            x = p->xm + hw * LOBATTO[j];
            double u = solve_u_local(px, u0, u1, x);
            y = bez(py, u);
            dydx = bez_du(py, u) / bez_du(px, u);
        }
        double t = (x - p->xm) * p->ihw, dydt = dydx * hw; /* the t the runtime computes */
        double tk = 1.0, tk1 = 0.0; /* t^k and k t^(k-1) */
        for (int k = 0; k < NCOEF; k++) {
            A[2 * j][k] = tk;
            A[2 * j + 1][k] = tk1;
            tk1 = (k + 1) * tk;
            tk *= t;
        }
        A[2 * j][NCOEF] = y;
        A[2 * j + 1][NCOEF] = dydt;
    }
    solve_dense(NCOEF, A, p->a);
}

/* Largest verified error of a piece, in units of the construction target (> 1 fails; a
 * non-finite result counts as failing). The reference at each sample is the Bezier at the
 * sample's own double x (node_point). */
static double piece_error(const occ_curve *c, int s, double u0, double u1, double tol_v,
                          double tol_s, occ_curve_piece *fitted)
{
    fit_piece(c, s, u0, u1, fitted);
    double worst = 0.0;
    for (int k = 1; k <= VERIFY_POINTS; k++) {
        double u = u0 + (u1 - u0) * k / (VERIFY_POINTS + 1), y, slope;
        double x = node_point(c, s, u, &y, &slope);
        double dy, v = piece_eval(fitted, x, &dy);
        double e = fmax(fabs(v - y) / tol_v, fabs(dy - slope) / tol_s);
        if (!(e <= worst))
            worst = isnan(e) ? INFINITY : e;
    }
    return worst;
}

/* Guide entry b: the last piece starting at or before the bucket's left edge, less a margin
 * of 1e-9 of the domain so that rounding in (x - x_lo) * scale can never put x in a bucket
 * whose entry starts after x. */
static void build_guide(occ_curve *c)
{
    double w = c->x_hi - c->x_lo;
    int i = 0;
    c->guide_scale = OCC_CURVE_GUIDE / w;
    for (int b = 0; b < OCC_CURVE_GUIDE; b++) {
        double edge = c->x_lo + w * b / OCC_CURVE_GUIDE - 1e-9 * w;
        while (i + 1 < c->n_pieces && c->piece_start[i + 1] <= edge)
            i++;
        c->guide[b] = (unsigned char)i;
    }
}

int occ_curve_tabulate(occ_curve *c)
{
    /* the scales of the bounds: the range of the knot values (a C-shaped corner stays
     * between its end values) and the largest knot slope (its slope is monotone too) */
    double ymin = INFINITY, ymax = -INFINITY, smax = 1.0;
    for (int s = 0; s < c->n_segments; s++) {
        const double *px = c->px[s], *py = c->py[s];
        ymin = fmin(ymin, fmin(py[0], py[5]));
        ymax = fmax(ymax, fmax(py[0], py[5]));
        smax = fmax(smax, fabs((py[1] - py[0]) / (px[1] - px[0])));
        smax = fmax(smax, fabs((py[5] - py[4]) / (px[5] - px[4])));
    }
    double yr = ymax > ymin ? ymax - ymin : 1.0;
    double tol_v = VERIFY_VALUE * yr, tol_s = VERIFY_SLOPE * smax;

    /* adaptive halving in u; pieces kept in x order, each with its fitted polynomial */
    struct { int seg; double u0, u1, err; occ_curve_piece fit; } w[OCC_CURVE_MAX_PIECES];
    int n = c->n_segments;
    for (int s = 0; s < n; s++) {
        w[s].seg = s;
        w[s].u0 = 0.0;
        w[s].u1 = 1.0;
        w[s].err = piece_error(c, s, 0.0, 1.0, tol_v, tol_s, &w[s].fit);
    }
    while (n < OCC_CURVE_MAX_PIECES) {
        int j = 0;
        for (int k = 1; k < n; k++)
            if (w[k].err > w[j].err)
                j = k;
        if (w[j].err <= 1.0)
            break;
        memmove(&w[j + 2], &w[j + 1], sizeof w[0] * (size_t)(n - j - 1));
        double um = 0.5 * (w[j].u0 + w[j].u1);
        w[j + 1] = w[j];
        w[j].u1 = w[j + 1].u0 = um;
        w[j].err = piece_error(c, w[j].seg, w[j].u0, um, tol_v, tol_s, &w[j].fit);
        w[j + 1].err = piece_error(c, w[j + 1].seg, um, w[j + 1].u1, tol_v, tol_s, &w[j + 1].fit);
        n++;
    }

    double area = 0.0;
    for (int s = 0; s < c->n_segments; s++) {
        c->segment_area[s] = area;
        area += segment_integral(c, s, 1.0);
    }
    c->domain_area = area;
    c->n_pieces = n;
    c->n_exact_pieces = 0;
    for (int k = 0; k < n; k++) {
        int s = w[k].seg, bad = !(w[k].err <= 1.0);
        c->piece[k] = w[k].fit;
        if (bad) { /* no polynomial: marked for the exact path (is_exact_piece) */
            memset(&c->piece[k], 0, sizeof c->piece[k]);
            c->piece[k].ihw = NAN;
        }
        c->piece_start[k] = node_x(c, s, w[k].u0);
        c->piece_segment[k] = (unsigned char)(s | (bad ? EXACT_TAG : 0));
        c->n_exact_pieces += bad;
    }
    c->piece_start[n] = c->x_hi;
    /* piece_area: the exact integral from x_lo to the piece's start (Gauss-Legendre on the
     * segment up to u0) less the antiderivative's value there, so that the runtime's
     * piece_area + hw * antiderivative(t) is the integral from x_lo */
    for (int k = 0; k < n; k++) {
        double start = c->segment_area[w[k].seg] + segment_integral(c, w[k].seg, w[k].u0);
        c->piece_area[k] = is_exact_piece(&c->piece[k]) ? start /* unused */
            : start - piece_halfwidth(c, k) * piece_antiderivative(&c->piece[k], c->piece_start[k]);
    }
    build_guide(c);
    return c->n_exact_pieces;
}

/* ---- construction ---- */

int occ_bezier_corner(double x0, double y0, double dydx0, double x1, double y1, double dydx1,
                      double c, double px[6], double py[6])
{
    double xc, yc;
    /* the tangents' intersection; parallel tangents meet "half way" as in OpenSim */
    if (fabs(dydx0 - dydx1) > sqrt(DBL_EPSILON))
        xc = (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1);
    else
        xc = 0.5 * (x1 + x0);
    yc = (xc - x1) * dydx1 + y1;
    /* a C-shaped corner: the chord is longer than either side of the tangent triangle */
    double a = (xc - x0) * (xc - x0) + (yc - y0) * (yc - y0);
    double b = (xc - x1) * (xc - x1) + (yc - y1) * (yc - y1);
    double ch = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0);
    if (!(ch > a && ch > b) || !(c >= 0.0 && c <= 1.0))
        return OCC_MUSCLE_EPARAM;
    double x0m = x0 + c * (xc - x0), y0m = y0 + c * (yc - y0);
    double x1m = x1 + c * (xc - x1), y1m = y1 + c * (yc - y1);
    px[0] = x0; px[1] = x0m; px[2] = x0m; px[3] = x1m; px[4] = x1m; px[5] = x1;
    py[0] = y0; py[1] = y0m; py[2] = y0m; py[3] = y1m; py[4] = y1m; py[5] = y1;
    return OCC_MUSCLE_OK;
}

/* OpenSim's map of the user's curviness in [0, 1] to the corner fraction. */
static double scale_curviness(double curviness) { return 0.1 + 0.8 * curviness; }

/* Knots (x, y, slope) joined by corners into c; domain and extrapolation from the end knots;
 * then the evaluation table. The whole struct is cleared first so that two curves built from
 * the same parameters are byte-identical (unused table slots included). */
static int build_from_knots(occ_curve *c, int n_knots, const double (*k)[3], double cs[],
                            const char *what, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->n_segments = n_knots - 1;
    for (int s = 0; s < n_knots - 1; s++) {
        if (occ_bezier_corner(k[s][0], k[s][1], k[s][2], k[s + 1][0], k[s + 1][1], k[s + 1][2],
                              cs[s], c->px[s], c->py[s]) != OCC_MUSCLE_OK) {
            occ_errf(err, errlen, 0, "%s: segment %d is not a C-shaped corner", what, s + 1);
            return OCC_MUSCLE_EPARAM;
        }
    }
    c->x_lo = k[0][0];
    c->y_lo = k[0][1];
    c->slope_lo = k[0][2];
    c->x_hi = k[n_knots - 1][0];
    c->y_hi = k[n_knots - 1][1];
    c->slope_hi = k[n_knots - 1][2];
    occ_curve_tabulate(c);
    return OCC_MUSCLE_OK;
}

static int in01(double v) { return v >= 0.0 && v <= 1.0; }

occ_afl_params occ_afl_params_default(void)
{
    occ_afl_params p = {0.47 - 0.0259, 0.73, 1.8123, 0.8616, 0.1};
    return p;
}

int occ_curve_active_force_length(occ_curve *c, const occ_afl_params *p, char *err, size_t errlen)
{
    const char *W = "active force-length";
    double x0 = p->min_norm_active_fiber_length, x1 = p->transition_norm_fiber_length;
    double x2 = 1.0, x3 = p->max_norm_active_fiber_length;
    double ylow = p->minimum_value, dydx = p->shallow_ascending_slope;
    double reps = sqrt(DBL_EPSILON);
    if (!(x0 >= 0.0 && x1 > x0 + reps && x2 > x1 + reps && x3 > x2 + reps)) {
        occ_errf(err, errlen, 0, "%s: need 0 <= min_norm_active_fiber_length < "
                "transition_norm_fiber_length < 1 < max_norm_active_fiber_length", W);
        return OCC_MUSCLE_EPARAM;
    }
    if (!(ylow >= 0.0 && ylow < 1.0)) {
        occ_errf(err, errlen, 0, "%s: minimum_value must be in [0, 1)", W);
        return OCC_MUSCLE_EPARAM;
    }
    if (!(dydx >= 0.0 && dydx < (1.0 - ylow) / (x2 - x1))) {
        occ_errf(err, errlen, 0, "%s: shallow_ascending_slope must be in [0, %g)", W,
                (1.0 - ylow) / (x2 - x1));
        return OCC_MUSCLE_EPARAM;
    }
    /* OpenSim: curviness fixed at 1; shoulder half-width 5 % of x2 */
    double cc = scale_curviness(1.0);
    double xd = 0.05 * x2, xs = x2 - xd;
    double y1 = 1.0 - dydx * (xs - x1);
    double knots[6][3] = {
        {x0, ylow, 0.0},
        {x0 + 0.5 * (x1 - x0), 0.5 * y1, 1.25 * y1 / (x1 - x0)},   /* ascending limb */
        {x1 + 0.5 * (xs - x1), y1 + 0.5 * (1.0 - y1), dydx},       /* shallow plateau */
        {x2, 1.0, 0.0},
        {(x2 + xd) + 0.5 * (x3 - (x2 + xd)), 0.5, -1.0 / ((x3 - xd) - (x2 + xd))}, /* descending */
        {x3, ylow, 0.0}};
    double cs[5] = {cc, cc, cc, cc, cc};
    return build_from_knots(c, 6, (const double (*)[3])knots, cs, W, err, errlen);
}

occ_fv_params occ_fv_params_default(void)
{
    occ_fv_params p = {0.0, 0.25, 5.0, 0.0, 0.15, 1.4, 0.6, 0.9};
    return p;
}

static int fv_check(const occ_fv_params *p, char *err, size_t errlen)
{
    const char *W = "force-velocity";
    double fe = p->max_eccentric_velocity_force_multiplier;
    const char *why = NULL;
    if (!(fe > 1.0)) why = "max_eccentric_velocity_force_multiplier must be > 1";
    else if (!(p->concentric_slope_at_vmax >= 0.0 && p->concentric_slope_at_vmax < 1.0))
        why = "concentric_slope_at_vmax must be in [0, 1)";
    else if (!(p->concentric_slope_near_vmax > p->concentric_slope_at_vmax
               && p->concentric_slope_near_vmax <= 1.0))
        why = "concentric_slope_near_vmax must be in (concentric_slope_at_vmax, 1]";
    else if (!(p->isometric_slope > 1.0)) why = "isometric_slope must be > 1";
    else if (!(p->eccentric_slope_at_vmax >= 0.0 && p->eccentric_slope_at_vmax < fe - 1.0))
        why = "eccentric_slope_at_vmax must be in [0, max_eccentric_velocity_force_multiplier - 1)";
    else if (!(p->eccentric_slope_near_vmax >= p->eccentric_slope_at_vmax
               && p->eccentric_slope_near_vmax < fe - 1.0))
        why = "eccentric_slope_near_vmax must be in [eccentric_slope_at_vmax, "
              "max_eccentric_velocity_force_multiplier - 1)";
    else if (!in01(p->concentric_curviness) || !in01(p->eccentric_curviness))
        why = "curviness must be in [0, 1]";
    if (why) {
        occ_errf(err, errlen, 0, "%s: %s", W, why);
        return OCC_MUSCLE_EPARAM;
    }
    return OCC_MUSCLE_OK;
}

int occ_curve_force_velocity(occ_curve *c, const occ_fv_params *p, char *err, size_t errlen)
{
    int rc = fv_check(p, err, errlen);
    if (rc)
        return rc;
    double fe = p->max_eccentric_velocity_force_multiplier;
    double kc = p->concentric_slope_at_vmax, knc = p->concentric_slope_near_vmax;
    double ke = p->eccentric_slope_at_vmax, kne = p->eccentric_slope_near_vmax;
    /* the "near" knots at -0.9 and 0.9, on the mean of the two end slopes */
    double knots[5][3] = {
        {-1.0, 0.0, kc},
        {-0.9, 0.5 * knc * 0.1 + 0.5 * kc * 0.1, knc},
        {0.0, 1.0, p->isometric_slope},
        {0.9, fe - 0.5 * kne * 0.1 - 0.5 * ke * 0.1, kne},
        {1.0, fe, ke}};
    double cC = scale_curviness(p->concentric_curviness);
    double cE = scale_curviness(p->eccentric_curviness);
    double cs[4] = {cC, cC, cE, cE};
    return build_from_knots(c, 5, (const double (*)[3])knots, cs, "force-velocity", err, errlen);
}

occ_fpe_params occ_fpe_params_default(void)
{
    occ_fpe_params p = {0.0, 0.7, NAN, NAN, NAN};
    return p;
}

int occ_fpe_params_resolve(occ_fpe_params *p, char *err, size_t errlen)
{
    int n_nan = isnan(p->stiffness_at_low_force) + isnan(p->stiffness_at_one_norm_force)
              + isnan(p->curviness);
    if (n_nan == 0)
        return OCC_MUSCLE_OK;
    if (n_nan != 3) {
        occ_errf(err, errlen, 0, "fibre force-length: stiffness_at_low_force, "
                "stiffness_at_one_norm_force and curviness must all be given or all default");
        return OCC_MUSCLE_EPARAM;
    }
    /* OpenSim FiberForceLengthCurve::ensureCurveUpToDate, fitted curve */
    p->stiffness_at_one_norm_force = 2.0 / (p->strain_at_one_norm_force - p->strain_at_zero_force);
    p->stiffness_at_low_force = 0.2;
    p->curviness = 0.75;
    return OCC_MUSCLE_OK;
}

int occ_curve_fiber_force_length(occ_curve *c, const occ_fpe_params *p, char *err, size_t errlen)
{
    const char *W = "fibre force-length";
    double e0 = p->strain_at_zero_force, e1 = p->strain_at_one_norm_force;
    double klow = p->stiffness_at_low_force, kiso = p->stiffness_at_one_norm_force;
    const char *why = NULL;
    if (!(e1 > e0)) why = "strain_at_one_norm_force must exceed strain_at_zero_force";
    else if (!(kiso > 1.0 / (e1 - e0)))
        why = "stiffness_at_one_norm_force must exceed 1 / (strain span)";
    else if (!(klow > 0.0 && klow < 1.0 / (e1 - e0)))
        why = "stiffness_at_low_force must be in (0, 1 / (strain span))";
    else if (!in01(p->curviness)) why = "curviness must be in [0, 1]";
    if (why) {
        occ_errf(err, errlen, 0, "%s: %s", W, why);
        return OCC_MUSCLE_EPARAM;
    }
    double xz = 1.0 + e0, xi = 1.0 + e1;
    double dx = fmin(0.1 / kiso, 0.1 * (xi - xz));
    double xlow = xz + dx, xfoot = xz + 0.5 * (xlow - xz);
    double knots[3][3] = {{xz, 0.0, 0.0}, {xlow, klow * (xlow - xfoot), klow}, {xi, 1.0, kiso}};
    double cc = scale_curviness(p->curviness);
    double cs[2] = {cc, cc};
    return build_from_knots(c, 3, (const double (*)[3])knots, cs, W, err, errlen);
}

occ_tfl_params occ_tfl_params_default(void)
{
    occ_tfl_params p = {0.049, NAN, NAN, NAN};
    return p;
}

int occ_tfl_params_resolve(occ_tfl_params *p, char *err, size_t errlen)
{
    int n_nan = isnan(p->stiffness_at_one_norm_force) + isnan(p->norm_force_at_toe_end)
              + isnan(p->curviness);
    if (n_nan == 0)
        return OCC_MUSCLE_OK;
    if (n_nan != 3) {
        occ_errf(err, errlen, 0, "tendon force-length: stiffness_at_one_norm_force, "
                "norm_force_at_toe_end and curviness must all be given or all default");
        return OCC_MUSCLE_EPARAM;
    }
    /* OpenSim TendonForceLengthCurve::ensureCurveUpToDate, fitted curve */
    p->stiffness_at_one_norm_force = 1.375 / p->strain_at_one_norm_force;
    p->norm_force_at_toe_end = 2.0 / 3.0;
    p->curviness = 0.5;
    return OCC_MUSCLE_OK;
}

int occ_curve_tendon_force_length(occ_curve *c, const occ_tfl_params *p, char *err, size_t errlen)
{
    const char *W = "tendon force-length";
    double e0 = p->strain_at_one_norm_force, kiso = p->stiffness_at_one_norm_force;
    double ftoe = p->norm_force_at_toe_end;
    const char *why = NULL;
    if (!(e0 > 0.0)) why = "strain_at_one_norm_force must be > 0";
    else if (!(ftoe > 0.0 && ftoe < 1.0)) why = "norm_force_at_toe_end must be in (0, 1)";
    else if (!(kiso > 1.0 / e0)) why = "stiffness_at_one_norm_force must exceed 1 / strain";
    else if (!in01(p->curviness)) why = "curviness must be in [0, 1]";
    if (why) {
        occ_errf(err, errlen, 0, "%s: %s", W, why);
        return OCC_MUSCLE_EPARAM;
    }
    double xiso = 1.0 + e0;
    double xtoe = (ftoe - 1.0) / kiso + xiso;            /* the linear part starts here */
    double xfoot = 1.0 + (xtoe - 1.0) / 10.0;            /* its tangent meets y = 0 right of 1 */
    double ymid = 0.5 * ftoe;
    double xmid = (ymid - 1.0) / kiso + xiso;
    double kmid = ymid / (xmid - xfoot);
    double xctl = xfoot + 0.5 * (xmid - xfoot);
    double knots[3][3] = {{1.0, 0.0, 0.0}, {xctl, kmid * (xctl - xfoot), kmid}, {xtoe, ftoe, kiso}};
    double cc = scale_curviness(p->curviness);
    double cs[2] = {cc, cc};
    return build_from_knots(c, 3, (const double (*)[3])knots, cs, W, err, errlen);
}
