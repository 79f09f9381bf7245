/* SPDX-License-Identifier: Apache-2.0 */
/* fuzz_common.h — what the C fuzz targets share: the abort-on-violation check and the
 * input as an exact-size, NUL-terminated line (ASan then catches any read past it). */
#ifndef CABSUSP_FUZZ_COMMON_H
#define CABSUSP_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* A contract violation is a finding: abort, libFuzzer keeps the input. */
static inline void check(int ok)
{
    if (!ok) {
        abort();
    }
}

/* The bytes of data up to the first NUL (or all of them) as a malloc'd string of exactly
 * that length plus its NUL; the caller frees it. */
static inline char *fuzz_line_dup(const uint8_t *data, size_t size)
{
    size_t n = 0U;
    char *line;
    while (n < size && data[n] != 0U) {
        n++;
    }
    line = malloc(n + 1U);
    check(line != NULL);
    memcpy(line, data, n);
    line[n] = '\0';
    return line;
}

#endif /* CABSUSP_FUZZ_COMMON_H */
