/* test_contact_sections.c - the sections of boxes and cylinders (docs/contact.md section 4)
 * against an independent numerical value: 2000 random boxes and 2000 random cylinders (sizes,
 * orientations, depths) pressed into a large floor, where the patch is the body's section at
 * the floor's level; the reference clips a large square of that plane by the body's faces
 * (the box's 6, the cylinder's 32-sided prism of equal cross-section: 34) and takes the
 * polygon's area about its centroid. Depths past the body's centre check that the cut stops
 * there (the largest section of a centrally symmetric body). */
#include <math.h>
#include <string.h>

#include "contact/contact_area.h"
#include "contact_util.h"

#define PI 3.14159265358979323846

enum { TRIALS = 2000, PRISM_SIDES = 32, MAX_CORNERS = 64 };

static const double UP[3] = {0, 1, 0};

/* xorshift64: the same numbers on every platform */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ull;
static double uniform(double lo, double hi)
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return lo + (hi - lo) * (double)(rng_state >> 11) / 9007199254740992.0;
}

static void random_rotation(double R[9])
{
    double axis[3] = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    double n = sqrt(occ_dot(axis, axis));
    for (int k = 0; k < 3; k++) axis[k] /= n;
    occ_mat_axis_angle(axis, uniform(0, PI), R);
}

/* A face of the body: the half-space normal . x_geom <= offset. */
typedef struct face {
    double normal[3], offset;
} face;

/* The area of the plane y = level (world) inside the body of the given faces (geom frame at
 * pos, rot): a 20 m square in the plane clipped face by face (Sutherland-Hodgman). */
static double clipped_area(const face *f, int n_faces, const double pos[3], const double rot[9], double level)
{
    double poly[MAX_CORNERS][2] = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}, next[MAX_CORNERS][2];
    int n = 4;
    for (int i = 0; i < n_faces && n > 0; i++) {
        /* the face in the plane's coordinates (x, z): g . (x, level, z) - h with g = R n */
        double g[3];
        occ_mat_vec(rot, f[i].normal, g);
        double h = f[i].offset + occ_dot(g, pos) - g[1] * level, value[MAX_CORNERS];
        for (int k = 0; k < n; k++) value[k] = g[0] * poly[k][0] + g[2] * poly[k][1] - h;
        int m = 0;
        for (int k = 0; k < n; k++) {
            int j = (k + 1) % n;
            if (value[k] <= 0) next[m][0] = poly[k][0], next[m][1] = poly[k][1], m++;
            if ((value[k] <= 0) != (value[j] <= 0)) {
                double w = value[k] / (value[k] - value[j]);
                for (int c = 0; c < 2; c++) next[m][c] = poly[k][c] + w * (poly[j][c] - poly[k][c]);
                m++;
            }
        }
        n = m;
        memcpy(poly, next, sizeof(double) * 2 * (size_t)n);
    }
    if (n < 3) return 0;
    double cx = 0, cz = 0, twice = 0;
    for (int k = 0; k < n; k++) cx += poly[k][0] / n, cz += poly[k][1] / n;
    for (int k = 0; k < n; k++) {
        int j = (k + 1) % n;
        twice += (poly[k][0] - cx) * (poly[j][1] - cz) - (poly[j][0] - cx) * (poly[k][1] - cz);
    }
    return fabs(twice) / 2;
}

/* The body pressed into the floor (top at y = 0) so that its lowest point is `frac` of the way
 * from the floor's level to its centre, deeper than the centre for frac > 1. Returns the
 * patch's relative error against the clipped section at the level contact_area evaluates (just
 * inside the overlap, 1e-10 of the depth below the floor's top; the centre's level when
 * that is higher). */
static double relative_error(occ_geom *g, const face *faces, int n_faces, double frac, double *area)
{
    occ_geom floor_g = cu_geom(OCC_GEOMTYPE_BOX, 100, 1, 100);
    contact_shape floor, body;
    memset(&floor, 0, sizeof floor);
    memset(&body, 0, sizeof body);
    floor.geom = &floor_g, floor.pos[1] = -0.5, floor.orientation = 1;
    occ_mat_identity(floor.rot);
    body.geom = g, body.orientation = 1;
    random_rotation(body.rot);
    /* the extent below the centre along y (the true cylinder's, as contact_area's overlap) */
    double below = 0, axis_y[3] = {body.rot[3], body.rot[4], body.rot[5]};
    if (g->type == OCC_GEOMTYPE_BOX)
        for (int k = 0; k < 3; k++) below += fabs(axis_y[k]) * g->size[k] / 2;
    else
        below = fabs(axis_y[2]) * g->size[1] / 2 + g->size[0] * sqrt(fmax(0, 1 - axis_y[2] * axis_y[2]));
    double depth = frac * below;
    body.pos[0] = uniform(-0.1, 0.1), body.pos[1] = below - depth, body.pos[2] = uniform(-0.1, 0.1);
    double origin[3] = {0, 0, 0};
    *area = contact_area(&body, &floor, UP, depth, origin);
    double level = fmin(-1e-10 * depth, body.pos[1]);
    double reference = clipped_area(faces, n_faces, body.pos, body.rot, level);
    return fabs(*area - reference) / reference;
}

int main(void)
{
    /* Boxes 2 cm to 50 cm, depths 1e-3 to 1.5 of the extent down to the centre. Both values are
     * exact up to rounding; the worst conditioned (a vertex 1e-3 of the size deep, 1e-8 m^2)
     * loses 1e-12 to the level's rounding: 1e-9. */
    double worst_box = 0, smallest = 1, largest = 0;
    for (int t = 0; t < TRIALS; t++) {
        occ_geom g = cu_geom(OCC_GEOMTYPE_BOX, uniform(0.02, 0.5), uniform(0.02, 0.5), uniform(0.02, 0.5));
        face f[6];
        memset(f, 0, sizeof f);
        for (int k = 0; k < 3; k++) {
            f[2 * k].normal[k] = 1, f[2 * k + 1].normal[k] = -1;
            f[2 * k].offset = f[2 * k + 1].offset = g.size[k] / 2;
        }
        double area, frac = t % 4 == 3 ? uniform(1, 1.5) : exp(uniform(log(1e-3), 0));
        double e = relative_error(&g, f, 6, frac, &area);
        worst_box = fmax(worst_box, e), smallest = fmin(smallest, area), largest = fmax(largest, area);
        CHECK(e <= 1e-9);
    }

    /* Cylinders R 2 cm to 20 cm, L 2 cm to 50 cm, as contact_area slices them: the prism of
     * 32 sides with the circle's area (circumradius r, apothem r cos(pi/32)). */
    double worst_cylinder = 0;
    for (int t = 0; t < TRIALS; t++) {
        occ_geom g = cu_geom(OCC_GEOMTYPE_CYLINDER, uniform(0.02, 0.2), uniform(0.02, 0.5), 0);
        double r = g.size[0] * sqrt(2 * PI / (PRISM_SIDES * sin(2 * PI / PRISM_SIDES)));
        face f[PRISM_SIDES + 2];
        memset(f, 0, sizeof f);
        for (int i = 0; i < PRISM_SIDES; i++) {
            double mid = PI * (2 * i + 1) / PRISM_SIDES;
            f[i].normal[0] = cos(mid), f[i].normal[1] = sin(mid), f[i].offset = r * cos(PI / PRISM_SIDES);
        }
        f[PRISM_SIDES].normal[2] = 1, f[PRISM_SIDES + 1].normal[2] = -1;
        f[PRISM_SIDES].offset = f[PRISM_SIDES + 1].offset = g.size[1] / 2;
        double area, frac = t % 4 == 3 ? uniform(1, 1.5) : exp(uniform(log(3e-2), 0));
        double e = relative_error(&g, f, PRISM_SIDES + 2, frac, &area);
        worst_cylinder = fmax(worst_cylinder, e);
        CHECK(e <= 1e-9);
    }
    printf("sections against clipping, %d each: boxes (%.2e to %.2e m^2) within %.2e, cylinders within %.2e\n",
           TRIALS, smallest, largest, worst_box, worst_cylinder);
    return check_report("test_contact_sections");
}
