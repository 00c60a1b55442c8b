/* fnv.h - 64-bit FNV-1a hashing of bytes: start from OCC_FNV_OFFSET and feed. Used for batch
 * case IDs (src/batch/bt_id.c) and the controllers' set-up memo keys (src/control/setup_memo.c). */
#ifndef OCC_UTIL_FNV_H
#define OCC_UTIL_FNV_H

#include <stddef.h>
#include <stdint.h>

#define OCC_FNV_OFFSET 14695981039346656037ULL

uint64_t occ_fnv1a(uint64_t h, const void *data, size_t n);

#endif
