/* fnv.c - 64-bit FNV-1a; see fnv.h. */
#include "util/fnv.h"

uint64_t occ_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}
