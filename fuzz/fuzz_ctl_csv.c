/* SPDX-License-Identifier: Apache-2.0 */
/* fuzz_ctl_csv.c — csv_row_parse() (cabsusp-ctl's CSV reader, tools/ctl) on any bytes.
 *
 * Input: byte 0 = number of fields - 1 (mod 16), byte 1 = range (mod 4: cabsusp-ctl's two,
 * INT32_MIN..INT32_MAX and 0..65535, the whole int64 range, or -1000..1000), then the line;
 * it is copied, up to its first NUL, into a heap buffer of exactly that length + NUL.
 * Contract (abort on violation):
 *  - never reads out of bounds; on error the offending field index is < n_fields;
 *  - on success every value is within [min, max], and the values printed back as decimal
 *    integers joined by commas parse (OK) to the same values.
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv_row.h"
#include "fuzz_common.h"

#define MAX_FIELDS 16U

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const int64_t lo[4] = { INT32_MIN, 0, INT64_MIN, -1000 };
    static const int64_t hi[4] = { INT32_MAX, 65535, INT64_MAX, 1000 };
    uint32_t nf;
    int64_t mn, mx;
    int64_t v[MAX_FIELDS], v2[MAX_FIELDS];
    char out[MAX_FIELDS * 24U];
    size_t pos = 0U;
    char *line;
    csv_row_result_t r;
    uint32_t i;
    if (size < 2U) {
        return 0;
    }
    nf = (uint32_t)(data[0] % MAX_FIELDS) + 1U;
    mn = lo[data[1] % 4U];
    mx = hi[data[1] % 4U];
    data += 2;
    size -= 2U;
    line = fuzz_line_dup(data, size);
    r = csv_row_parse(line, nf, mn, mx, v);
    free(line);
    if (r.status != CSV_ROW_OK) {
        check(r.status == CSV_ROW_FIELD_COUNT || r.status == CSV_ROW_NOT_INTEGER ||
              r.status == CSV_ROW_RANGE);
        if (r.status != CSV_ROW_FIELD_COUNT) {
            check(r.field < nf);
        }
        return 0;
    }
    for (i = 0U; i < nf; ++i) {
        int w;
        check(v[i] >= mn && v[i] <= mx);
        w = snprintf(out + pos, sizeof(out) - pos, "%s%" PRId64, i == 0U ? "" : ",", v[i]);
        check(w > 0 && (size_t)w < sizeof(out) - pos);
        pos += (size_t)w;
    }
    r = csv_row_parse(out, nf, mn, mx, v2);
    check(r.status == CSV_ROW_OK);
    check(memcmp(v, v2, nf * sizeof(v[0])) == 0);
    return 0;
}
