/* contact_area.h - the area of a contact patch for the stress model (docs/contact.md
 * section 4): where the two undeformed surfaces cross, a plane normal to the contact normal
 * cuts both geoms; each side's section is the projection on that plane of its part beyond
 * the plane, and the patch is the smaller of the two, at the level where it is largest. */
#ifndef OCC_CONTACT_AREA_H
#define OCC_CONTACT_AREA_H

#include "occusim/model.h"

/* A geom at its current world pose. Meshes also carry their world vertices (3 per vertex,
 * filled by contact_area_place) and their orientation (+1 outward triangles, -1 inward). */
typedef struct contact_shape {
    const occ_geom *geom;
    double pos[3], rot[9];
    double *world;
    double orientation;
} contact_shape;

/* Transforms a mesh's vertices to the world (no-op for primitives). */
void contact_area_place(contact_shape *s);

/* Patch area (m^2) of shapes a and b overlapping by `depth` along `normal` (unit, from b to a);
 * `point` is the deepest contact point, taken as the middle of the overlap when both are
 * meshes (their extremes are not known locally). */
double contact_area(const contact_shape *a, const contact_shape *b, const double normal[3], double depth,
                    const double point[3]);

#endif
