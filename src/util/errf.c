/* errf.c - see errf.h. */
#include "util/errf.h"

#include <stdio.h>

int occ_verrf(char *err, size_t errlen, int status, const char *fmt, va_list ap)
{
    if (err && errlen) vsnprintf(err, errlen, fmt, ap);
    return status;
}

int occ_errf(char *err, size_t errlen, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    occ_verrf(err, errlen, status, fmt, ap);
    va_end(ap);
    return status;
}
