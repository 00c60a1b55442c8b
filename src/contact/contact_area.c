/* contact_area.c - contact patch areas from the geometry; see contact_area.h and
 * docs/contact.md section 4. */
#include "contact/contact_area.h"

#include <math.h>

#include "math/rot.h"

#define CONTACT_PI 3.14159265358979323846

enum { PRISM_SIDES = 32 }; /* cylinders are sliced as prisms of this many sides */
enum { PRISM_VERTICES = 2 * PRISM_SIDES, PRISM_FACES = PRISM_SIDES + 2, PRISM_CORNERS = 7 * PRISM_SIDES + 2 };

/* One side of a patch prepared for its sections along the cut direction u (its part with
 * u.x >= level counts): what does not depend on the level, computed once per patch. */
typedef struct side {
    const contact_shape *s;
    double u[3];        /* world */
    double centre;      /* u . the geom's centre */
    double top[2];      /* sphere: its extreme along u; capsule: the end spheres' extremes */
    double projected_length; /* capsule: of its axis on the plane */
    /* box: the face most facing u (its half-sizes across: p >= q along u), the box's
     * half-extent along u through it (w), the face's area and 1 / |u . its normal| */
    double p, q, w, face, inv_facing;
    /* cylinder: the prism's corners in the geom frame, their heights along u, and its faces
     * as cycles of corners (the first repeated) from face_start[f] to face_start[f + 1] */
    double u_local[3];
    double v[PRISM_VERTICES][3], height[PRISM_VERTICES];
    int face_start[PRISM_FACES + 1], corner[PRISM_CORNERS];
} side;

void contact_area_place(contact_shape *s)
{
    const occ_geom *g = s->geom;
    if (g->type != OCC_GEOMTYPE_MESH) return;
    for (int v = 0; v < g->n_vertices; v++) {
        occ_mat_vec(s->rot, g->vertices + 3 * v, s->world + 3 * v);
        for (int k = 0; k < 3; k++) s->world[3 * v + k] += s->pos[k];
    }
}

static void axis_of(const double rot[9], int k, double a[3])
{
    a[0] = rot[k], a[1] = rot[3 + k], a[2] = rot[6 + k];
}

/* max u.x over a primitive (a mesh's extreme is taken from the other side, see contact_area). */
static double support(const contact_shape *s, const double u[3])
{
    const double *sz = s->geom->size;
    double c = occ_dot(u, s->pos), a[3];
    axis_of(s->rot, 2, a);
    double ua = fabs(occ_dot(u, a));
    occ_geom_type t = s->geom->type;
    if (t == OCC_GEOMTYPE_SPHERE) return c + sz[0];
    if (t == OCC_GEOMTYPE_CAPSULE) return c + ua * sz[1] / 2 + sz[0];
    if (t == OCC_GEOMTYPE_CYLINDER) return c + ua * sz[1] / 2 + sz[0] * sqrt(fmax(0, 1 - ua * ua));
    for (int k = 0; k < 3; k++) { /* a box */
        axis_of(s->rot, k, a);
        c += fabs(occ_dot(u, a)) * sz[k] / 2;
    }
    return c;
}

/* A box: the face whose normal is closest to u (the first of equals) and the strip's data. */
static void box_prepare(side *sd)
{
    const double *size = sd->s->geom->size;
    double u[3];
    occ_mat_tvec(sd->s->rot, sd->u, u);
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(u[i]) > fabs(u[k])) k = i;
    int i = (k + 1) % 3, j = (k + 2) % 3;
    double pi = fabs(u[i]) * size[i] / 2, pj = fabs(u[j]) * size[j] / 2;
    sd->p = fmax(pi, pj), sd->q = fmin(pi, pj);
    sd->w = fabs(u[k]) * size[k] / 2;
    sd->face = size[i] * size[j];
    sd->inv_facing = 1 / fabs(u[k]);
}

/* A cylinder as a prism of equal cross-section: corners and faces in the geom frame, and
 * the corners' heights along u. */
static void prism_prepare(side *sd)
{
    const occ_geom *g = sd->s->geom;
    /* corner 2i on the bottom (z < 0), 2i + 1 on the top, i counter-clockwise about z */
    double r = g->size[0] * sqrt(2 * CONTACT_PI / (PRISM_SIDES * sin(2 * CONTACT_PI / PRISM_SIDES)));
    int *start = sd->face_start, *corner = sd->corner, nc = 0;
    for (int i = 0; i < PRISM_SIDES; i++) {
        double t = 2 * CONTACT_PI * i / PRISM_SIDES;
        for (int e = 0; e < 2; e++) {
            sd->v[2 * i + e][0] = r * cos(t), sd->v[2 * i + e][1] = r * sin(t);
            sd->v[2 * i + e][2] = (e ? 0.5 : -0.5) * g->size[1];
        }
        int j = (i + 1) % PRISM_SIDES, side_face[5] = {2 * i, 2 * j, 2 * j + 1, 2 * i + 1, 2 * i};
        start[i] = nc;
        for (int k = 0; k < 5; k++) corner[nc++] = side_face[k];
    }
    start[PRISM_SIDES] = nc;
    for (int i = 0; i <= PRISM_SIDES; i++) corner[nc++] = 2 * (i % PRISM_SIDES) + 1;
    start[PRISM_SIDES + 1] = nc;
    for (int i = PRISM_SIDES; i >= 0; i--) corner[nc++] = 2 * (i % PRISM_SIDES);
    start[PRISM_SIDES + 2] = nc;
    occ_mat_tvec(sd->s->rot, sd->u, sd->u_local);
    for (int i = 0; i < PRISM_VERTICES; i++) sd->height[i] = occ_dot(sd->u_local, sd->v[i]);
}

static void side_prepare(side *sd, const contact_shape *s, const double u[3])
{
    sd->s = s;
    for (int k = 0; k < 3; k++) sd->u[k] = u[k];
    sd->centre = occ_dot(u, s->pos);
    double r = s->geom->size[0], half = s->geom->size[1] / 2, a[3];
    switch (s->geom->type) {
    case OCC_GEOMTYPE_SPHERE: sd->top[0] = sd->centre + r; break;
    case OCC_GEOMTYPE_CAPSULE: {
        axis_of(s->rot, 2, a);
        double ua = occ_dot(u, a);
        sd->top[0] = sd->centre + ua * half + r;
        sd->top[1] = sd->centre - ua * half + r;
        sd->projected_length = 2 * half * sqrt(fmax(0, 1 - ua * ua));
        break;
    }
    case OCC_GEOMTYPE_BOX: box_prepare(sd); break;
    case OCC_GEOMTYPE_CYLINDER: prism_prepare(sd); break;
    case OCC_GEOMTYPE_MESH: break;
    }
}

/* Chord half-width of a circle of radius r cut at height h from its rim (h clamped to r). */
static double chord(double r, double h)
{
    h = fmin(fmax(h, 0), r);
    return sqrt(fmax(0, 2 * r * h - h * h));
}

/* Integral of 2 chord(r, t) dt from 0 to h: a circular segment, then a band of width 2r;
 * `a` = chord(r, h). */
static double segment_integral(double r, double h, double a)
{
    if (h <= 0) return 0;
    double t = fmin(h, r), seg = r * r * acos((r - t) / r) - (r - t) * a;
    return seg + 2 * r * fmax(0, h - r);
}

static double sphere_section(const side *sd, double level)
{
    double r = sd->s->geom->size[0], a = chord(r, sd->top[0] - level);
    return CONTACT_PI * a * a;
}

/* The union of the end spheres' sections and the strip swept between them, with the cut
 * height varying linearly along the axis. */
static double capsule_section(const side *sd, double level)
{
    double r = sd->s->geom->size[0], projected_length = sd->projected_length;
    double h1 = sd->top[0] - level, h2 = sd->top[1] - level;
    double a1 = chord(r, h1), a2 = chord(r, h2), strip;
    if (fabs(h1 - h2) < 1e-12 * r)
        strip = 2 * a1 * projected_length;
    else
        strip = projected_length * (segment_integral(r, h1, a1) - segment_integral(r, h2, a2)) / (h1 - h2);
    return CONTACT_PI * (a1 * a1 + a2 * a2) / 2 + strip;
}

/* The area of the rectangle of the box's face (half-sizes across, scaled by |u| along
 * them: p >= q) where s = the face coordinates' part of u.x is at most t <= 0: s is the sum of
 * two uniform variables on [-p, p] and [-q, q], a trapezoid distribution. */
static double face_below(const side *sd, double t)
{
    double p = sd->p, q = sd->q;
    if (t <= -(p + q)) return 0;
    if (t <= q - p) return sd->face * (t + p + q) * (t + p + q) / (8 * p * q);
    return sd->face * (t + p) / (2 * p);
}

/* A box cut by the plane u.x = level (never past the centre: the largest section of a
 * centrally symmetric body). Projected along the normal k of the face most facing u, the
 * section is the face's part where s = u.x - u_k x_k lies in the strip [cut - w, cut + w]
 * (the box's thickness along k, seen along u); its area over |u_k| is the section's. The
 * parts at or below a level t <= 0 are computed directly, those above t > 0 as the part
 * below -t by symmetry, so that small sections do not come from differences of large ones. */
static double box_section(const side *sd, double level)
{
    double cut = fmax(level - sd->centre, 0), t1 = cut - sd->w, t2 = cut + sd->w, projected;
    if (t1 > 0)
        projected = face_below(sd, -t1) - face_below(sd, -t2);
    else
        projected = sd->face - face_below(sd, -t2) - face_below(sd, t1);
    return fmax(projected, 0) * sd->inv_facing;
}

/* The point where the plane crosses the edge from corner i (height ti) to corner j (tj). */
static void crossing(const side *sd, int i, int j, double ti, double tj, double x[3])
{
    double f = ti / (ti - tj);
    for (int k = 0; k < 3; k++) x[k] = sd->v[i][k] + f * (sd->v[j][k] - sd->v[i][k]);
}

/* The prism cut by the plane u.x = level (never past the centre), without ordering the
 * section's corners: walking each face's cycle, the plane leaves the part beyond it at a
 * point X and enters it at a point E, and the segments E -> X run clockwise about u around
 * the section, so its area is the sum of (X x E) . u / 2 over the faces. */
static double prism_section(const side *sd, double level)
{
    double cut = fmax(level - sd->centre, 0), t[PRISM_VERTICES], twice = 0;
    const double *u = sd->u_local;
    for (int i = 0; i < PRISM_VERTICES; i++) t[i] = sd->height[i] - cut;
    for (int f = 0; f < PRISM_FACES; f++) {
        const int *cycle = sd->corner + sd->face_start[f];
        int n = sd->face_start[f + 1] - sd->face_start[f] - 1, found = 0;
        double x[3], e[3];
        for (int k = 0; k < n && found < 2; k++) {
            int i = cycle[k], j = cycle[k + 1];
            int in_i = t[i] >= 0, in_j = t[j] >= 0;
            if (in_i == in_j) continue;
            crossing(sd, i, j, t[i], t[j], in_i ? x : e);
            found++;
        }
        if (found < 2) continue;
        twice += (x[1] * e[2] - x[2] * e[1]) * u[0] + (x[2] * e[0] - x[0] * e[2]) * u[1] +
                 (x[0] * e[1] - x[1] * e[0]) * u[2];
    }
    return fmax(twice / 2, 0);
}

/* The mesh's triangles facing along u, clipped to u.x >= level, projected on the plane. */
static double mesh_section(const side *sd, double level)
{
    const contact_shape *s = sd->s;
    const occ_geom *g = s->geom;
    const double *u = sd->u;
    double total = 0;
    for (int f = 0; f < g->n_triangles; f++) {
        const double *q[3];
        double t[3], e1[3], e2[3], n[3];
        for (int i = 0; i < 3; i++) {
            q[i] = s->world + 3 * g->triangles[3 * f + i];
            t[i] = occ_dot(u, q[i]) - level;
        }
        if (t[0] <= 0 && t[1] <= 0 && t[2] <= 0) continue;
        for (int k = 0; k < 3; k++) e1[k] = q[1][k] - q[0][k], e2[k] = q[2][k] - q[0][k];
        occ_cross(e1, e2, n);
        double facing = s->orientation * occ_dot(u, n);
        if (facing <= 0) continue;
        if (t[0] >= 0 && t[1] >= 0 && t[2] >= 0) {
            total += facing / 2;
            continue;
        }
        /* clip against the plane (Sutherland-Hodgman, one plane): at most 4 corners */
        double poly[4][3], area[3] = {0, 0, 0};
        int m = 0;
        for (int i = 0; i < 3; i++) {
            int j = (i + 1) % 3;
            if (t[i] >= 0)
                for (int k = 0; k < 3; k++) poly[m][k] = q[i][k];
            if (t[i] >= 0) m++;
            if ((t[i] >= 0) != (t[j] >= 0)) {
                double w = t[i] / (t[i] - t[j]);
                for (int k = 0; k < 3; k++) poly[m][k] = q[i][k] + w * (q[j][k] - q[i][k]);
                m++;
            }
        }
        for (int i = 0; i < m; i++) {
            double c[3];
            occ_cross(poly[i], poly[(i + 1) % m], c);
            for (int k = 0; k < 3; k++) area[k] += c[k] / 2;
        }
        total += fmax(0, s->orientation * occ_dot(u, area));
    }
    return total;
}

static double section(const side *sd, double level)
{
    switch (sd->s->geom->type) {
    case OCC_GEOMTYPE_SPHERE: return sphere_section(sd, level);
    case OCC_GEOMTYPE_CAPSULE: return capsule_section(sd, level);
    case OCC_GEOMTYPE_BOX: return box_section(sd, level);
    case OCC_GEOMTYPE_CYLINDER: return prism_section(sd, level);
    case OCC_GEOMTYPE_MESH: return mesh_section(sd, level);
    }
    return 0;
}

/* The two sides along the normal n: a's part with n.x <= P (cut along -n at level -P), which
 * grows with P, and b's part with n.x >= P, which shrinks. */
typedef struct patch_sides {
    side a, b;
} patch_sides;

static double section_a(const patch_sides *p, double P) { return section(&p->a, -P); }
static double section_b(const patch_sides *p, double P) { return section(&p->b, P); }

/* The largest min(section a, section b) between levels lo and hi, where a < b at lo and a > b
 * at hi: at their crossing, found by the Illinois variant of regula falsi, which keeps the
 * bracket (and bisects every third step if the bracket has not halved since the last check).
 * The optimum lies between the value reached at an end, max(a(lo), b(hi)), and
 * min(a(hi), b(lo)); it stops when these agree to 1e-12 (or the bracket is 1e-12 of the overlap
 * wide: a section that jumps, a face at the crossing) and returns the value reached. */
static double crossing_area(const patch_sides *p, double lo, double hi, double a_lo, double b_lo, double a_hi,
                            double b_hi)
{
    double f_lo = a_lo - b_lo, f_hi = a_hi - b_hi, min_width = 1e-12 * (hi - lo), width_before = hi - lo;
    int kept = 0; /* +1: hi moved last time, -1: lo moved */
    for (int it = 0; it < 200; it++) {
        double reached = fmax(a_lo, b_hi), bound = fmin(a_hi, b_lo);
        if (bound - reached <= 1e-12 * bound || hi - lo <= min_width) break;
        double P = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        if (it % 3 == 2) {
            if (hi - lo > 0.5 * width_before) P = 0.5 * (lo + hi);
            width_before = hi - lo;
        }
        if (!(P > lo && P < hi)) P = 0.5 * (lo + hi);
        double a = section_a(p, P), b = section_b(p, P);
        if (a < b) {
            lo = P, a_lo = a, b_lo = b, f_lo = a - b;
            if (kept < 0) f_hi /= 2; /* Illinois: the end kept twice counts half */
            kept = -1;
        } else {
            hi = P, a_hi = a, b_hi = b, f_hi = a - b;
            if (kept > 0) f_lo /= 2;
            kept = 1;
        }
    }
    return fmax(a_lo, b_hi);
}

double contact_area(const contact_shape *a, const contact_shape *b, const double normal[3], double depth,
                    const double point[3])
{
    /* the overlap spans P_lo (a's extreme towards b) to P_hi (b's extreme towards a); a
     * mesh's extreme comes from the other shape and the depth, or from the point */
    int mesh_a = a->geom->type == OCC_GEOMTYPE_MESH, mesh_b = b->geom->type == OCC_GEOMTYPE_MESH;
    double minus_n[3] = {-normal[0], -normal[1], -normal[2]}, lo, hi;
    if (!mesh_a) {
        lo = -support(a, minus_n);
        hi = mesh_b ? lo + depth : support(b, normal);
    } else if (!mesh_b) {
        hi = support(b, normal);
        lo = hi - depth;
    } else {
        lo = occ_dot(normal, point) - depth / 2;
        hi = lo + depth;
    }
    patch_sides p;
    side_prepare(&p.a, a, minus_n);
    side_prepare(&p.b, b, normal);
    /* the patch is the largest min(section a, section b) over the plane's level: where the
     * two undeformed surfaces cross. First the two ends (a flat face on one side), just inside
     * the overlap so that a face exactly at the level is not lost to rounding. */
    double eps = 1e-10 * (hi - lo);
    double a_hi = section_a(&p, hi - eps), b_hi = section_b(&p, hi - eps);
    if (a_hi <= b_hi) return a_hi;
    double a_lo = section_a(&p, lo + eps), b_lo = section_b(&p, lo + eps);
    if (b_lo <= a_lo) return b_lo;
    return crossing_area(&p, lo + eps, hi - eps, a_lo, b_lo, a_hi, b_hi);
}
