/* test_contact_area.c - contact patch areas (docs/contact.md section 4) against closed forms:
 * sphere on a face (cap base pi (2 R d - d^2)), two spheres (their intersection circle), a
 * capsule lying on a face (pi a^2 + 2 a L), a box face on a larger face, a cube's vertex and
 * edge (triangle and strip sections), a cylinder on its end and on its side, a mesh
 * octahedron's vertex (a square of half-diagonal d), and the crossing of two sections (a
 * sphere pressed onto a cube's edge and onto its vertex: a quadratic equation each). */
#include <math.h>
#include <string.h>

#include "contact/contact_area.h"
#include "contact_util.h"

#define PI 3.14159265358979323846

static contact_shape shape(const occ_geom *g, double x, double y, double z, double *world)
{
    contact_shape s;
    memset(&s, 0, sizeof s);
    s.geom = g;
    s.pos[0] = x, s.pos[1] = y, s.pos[2] = z;
    occ_mat_identity(s.rot);
    s.world = world;
    s.orientation = 1;
    return s;
}

/* The floor: a 4 m x 0.2 m x 4 m box whose top face is y = 0. */
static const double UP[3] = {0, 1, 0};

int main(void)
{
    const double d = 0.004, origin[3] = {0, 0, 0};
    occ_geom floor_g = cu_geom(OCC_GEOMTYPE_BOX, 4, 0.2, 4);
    contact_shape floor = shape(&floor_g, 0, -0.1, 0, NULL);

    /* sphere R = 0.05 pressed 4 mm into the floor: exact (the cap lies within the face) */
    occ_geom sph = cu_geom(OCC_GEOMTYPE_SPHERE, 0.05, 0, 0);
    contact_shape ball = shape(&sph, 0, 0.05 - d, 0, NULL);
    double cap = PI * (2 * 0.05 * d - d * d);
    CHECK_REL(contact_area(&ball, &floor, UP, d, origin), cap, 1e-9);
    /* the sides swapped (the normal reversed): the same patch */
    double down[3] = {0, -1, 0};
    CHECK_REL(contact_area(&floor, &ball, down, d, origin), cap, 1e-9);

    /* two spheres R1 = 0.05, R2 = 0.08 overlapping by d: the circle where they intersect
     * (the crossing is searched to 1e-12 of the area: 1e-9) */
    occ_geom sph2 = cu_geom(OCC_GEOMTYPE_SPHERE, 0.08, 0, 0);
    double c = 0.05 + 0.08 - d;
    contact_shape top = shape(&sph2, 0, c, 0, NULL);
    double x1 = (c * c + 0.05 * 0.05 - 0.08 * 0.08) / (2 * c), lens = PI * (0.05 * 0.05 - x1 * x1);
    double n_ab[3] = {0, -1, 0}; /* from the upper sphere (b) to the lower (a) */
    contact_shape low = shape(&sph, 0, 0, 0, NULL);
    CHECK_REL(contact_area(&low, &top, n_ab, d, origin), lens, 1e-9);

    /* capsule R = 0.04, L = 0.2 lying along z on the floor: a strip and two half discs */
    occ_geom cap_g = cu_geom(OCC_GEOMTYPE_CAPSULE, 0.04, 0.2, 0);
    contact_shape capsule = shape(&cap_g, 0, 0.04 - d, 0, NULL);
    double a = sqrt(2 * 0.04 * d - d * d);
    CHECK_REL(contact_area(&capsule, &floor, UP, d, origin), PI * a * a + 2 * a * 0.2, 1e-9);

    /* a 0.2 x 0.1 x 0.2 box face on the floor: the face, exactly */
    occ_geom box_g = cu_geom(OCC_GEOMTYPE_BOX, 0.2, 0.1, 0.2);
    contact_shape block = shape(&box_g, 0, 0.05 - d, 0, NULL);
    CHECK_REL(contact_area(&block, &floor, UP, d, origin), 0.04, 1e-12);

    /* a 0.1 m cube standing on a vertex (its diagonal vertical): the section at the floor is
     * an equilateral triangle of side sqrt(6) d, area 3 sqrt(3)/2 d^2 */
    occ_geom cube_g = cu_geom(OCC_GEOMTYPE_BOX, 0.1, 0.1, 0.1);
    contact_shape cube = shape(&cube_g, 0, 0.05 * sqrt(3.0) - d, 0, NULL);
    double diag[3] = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)}, axis[3];
    occ_cross(diag, down, axis);
    double len = sqrt(occ_dot(axis, axis));
    for (int k = 0; k < 3; k++) axis[k] /= len;
    occ_mat_axis_angle(axis, acos(occ_dot(diag, down)), cube.rot);
    CHECK_REL(contact_area(&cube, &floor, UP, d, origin), 1.5 * sqrt(3.0) * d * d, 1e-9);

    /* the cube on an edge (rotated 45 deg about z): a strip 0.1 m long, 2 d wide */
    contact_shape edge = shape(&cube_g, 0, 0.05 * sqrt(2.0) - d, 0, NULL);
    double z[3] = {0, 0, 1};
    occ_mat_axis_angle(z, PI / 4, edge.rot);
    CHECK_REL(contact_area(&edge, &floor, UP, d, origin), 0.1 * 2 * d, 1e-9);

    /* a cylinder R = 0.06 on its end (the prism keeps the disc's area: exact) and on its side
     * (the 32-sided prism's strip: within 2 % of 2 sqrt(2 R d - d^2) L) */
    occ_geom cyl_g = cu_geom(OCC_GEOMTYPE_CYLINDER, 0.06, 0.1, 0);
    contact_shape end = shape(&cyl_g, 0, 0.05 - d, 0, NULL);
    double x[3] = {1, 0, 0};
    occ_mat_axis_angle(x, PI / 2, end.rot);
    CHECK_REL(contact_area(&end, &floor, UP, d, origin), PI * 0.06 * 0.06, 1e-9);
    contact_shape side = shape(&cyl_g, 0, 0.06 - d, 0, NULL);
    double side_area = contact_area(&side, &floor, UP, d, origin);
    CHECK_REL(side_area, 2 * sqrt(2 * 0.06 * d - d * d) * 0.1, 0.02);

    /* a mesh octahedron (circumradius 0.1) on a vertex: a square of half-diagonal d */
    double v[18] = {0.1, 0, 0, -0.1, 0, 0, 0, 0.1, 0, 0, -0.1, 0, 0, 0, 0.1, 0, 0, -0.1}, world[18];
    int t[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    occ_geom oct = cu_geom(OCC_GEOMTYPE_MESH, 0, 0, 0);
    oct.n_vertices = 6, oct.n_triangles = 8, oct.vertices = v, oct.triangles = t;
    contact_shape gem = shape(&oct, 0, 0.1 - d, 0, world);
    contact_area_place(&gem);
    CHECK_REL(contact_area(&gem, &floor, UP, d, origin), 2 * d * d, 1e-9);
    /* inward triangles with orientation -1: the same */
    int ti[24];
    for (int f = 0; f < 8; f++) ti[3 * f] = t[3 * f], ti[3 * f + 1] = t[3 * f + 2], ti[3 * f + 2] = t[3 * f + 1];
    oct.triangles = ti;
    gem.orientation = -1;
    CHECK_REL(contact_area(&gem, &floor, UP, d, origin), 2 * d * d, 1e-9);

    /* the ball (R = 0.05, side a) pressed d into the cube's edge (side b, rotated 45 deg about
     * z, edge up at y = 0): at a level x above the ball's bottom the ball's section is the cap
     * pi (2 R x - x^2), the cube's the strip 2 (d - x) * 0.1; the patch is where they cross:
     * pi x^2 - (2 pi R + 0.2) x + 0.2 d = 0. The crossing is searched to 1e-12 of the area, the
     * closed form rounds to 1e-15: 1e-10. */
    contact_shape ridge = shape(&cube_g, 0, -0.05 * sqrt(2.0), 0, NULL);
    memcpy(ridge.rot, edge.rot, sizeof ridge.rot);
    ball.pos[1] = 0.05 - d;
    double B = 2 * PI * 0.05 + 0.2, x_edge = 4 * 0.1 * d / (B + sqrt(B * B - 8 * PI * 0.1 * d));
    double on_edge = 0.2 * (d - x_edge);
    CHECK_REL(contact_area(&ball, &ridge, UP, d, origin), on_edge, 1e-10);

    /* the same ball on the cube's vertex (diagonal up): the cube's section is the triangle
     * k (d - x)^2, k = 3 sqrt(3) / 2, so (k + pi) x^2 - (2 k d + 2 pi R) x + k d^2 = 0 */
    contact_shape peak = shape(&cube_g, 0, -0.05 * sqrt(3.0), 0, NULL);
    occ_cross(diag, UP, axis);
    len = sqrt(occ_dot(axis, axis));
    for (int k = 0; k < 3; k++) axis[k] /= len;
    occ_mat_axis_angle(axis, acos(occ_dot(diag, UP)), peak.rot);
    double k3 = 1.5 * sqrt(3.0), Bv = 2 * k3 * d + 2 * PI * 0.05;
    double x_vertex = 2 * k3 * d * d / (Bv + sqrt(Bv * Bv - 4 * (k3 + PI) * k3 * d * d));
    double on_vertex = k3 * (d - x_vertex) * (d - x_vertex);
    CHECK_REL(contact_area(&ball, &peak, UP, d, origin), on_vertex, 1e-10);

    printf("sphere cap %.4e, lens %.4e, capsule %.4e, face %.4e, vertex %.4e, edge %.4e, disc %.4e, "
           "cylinder side %.4e (analytic %.4e), octahedron %.4e, ball on an edge %.4e, on a vertex %.4e m^2\n",
           cap, lens, PI * a * a + 0.4 * a, 0.04, 1.5 * sqrt(3.0) * d * d, 0.2 * d, PI * 0.0036, side_area,
           0.2 * sqrt(0.12 * d - d * d), 2 * d * d, on_edge, on_vertex);
    return check_report("test_contact_area");
}
