/* errf.h - the one formatter behind every "errors are values" message of the library.
 *
 * occ_errf writes the formatted message into err (at most errlen bytes, always terminated;
 * nothing when err is NULL or errlen is 0) and returns status, so that a failing function can
 * end with `return occ_errf(err, errlen, 1, "file.yaml:%d: ...", line);`. No allocation. */
#ifndef OCC_UTIL_ERRF_H
#define OCC_UTIL_ERRF_H

#include <stdarg.h>
#include <stddef.h>

int occ_errf(char *err, size_t errlen, int status, const char *fmt, ...) __attribute__((format(printf, 4, 5)));

/* The same from a va_list (for formatters that add a prefix of their own). */
int occ_verrf(char *err, size_t errlen, int status, const char *fmt, va_list ap) __attribute__((format(printf, 4, 0)));

#endif
