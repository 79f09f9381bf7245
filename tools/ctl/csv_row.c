/* SPDX-License-Identifier: Apache-2.0 */
/* csv_row.c — strict CSV row parsing (see csv_row.h). */
#include <string.h>
#include "csv_row.h"

/* Length of line without its trailing "\n" / "\r\n". */
static size_t csv_row_content_len(const char *line)
{
    size_t n = strlen(line);
    if ((n > 0U) && (line[n - 1U] == '\n')) {
        n--;
    }
    if ((n > 0U) && (line[n - 1U] == '\r')) {
        n--;
    }
    return n;
}

int csv_row_is_header(const char *line, const char *header)
{
    size_t n = csv_row_content_len(line);
    return (n == strlen(header)) && (strncmp(line, header, n) == 0);
}

csv_row_result_t csv_row_parse(const char *line, uint32_t n_fields, int64_t min,
                               int64_t max, int64_t out[])
{
    csv_row_result_t res = { CSV_ROW_OK, 0U };
    size_t len = csv_row_content_len(line);
    size_t pos = 0U;
    uint32_t field = 0U;
    int done = 0;

    while ((done == 0) && (res.status == CSV_ROW_OK)) {
        int negative = 0;
        int digits = 0;
        int overflow = 0;
        uint64_t mag = 0U;
        if (field >= n_fields) {
            res.status = CSV_ROW_FIELD_COUNT;
            res.field = field;
            break;
        }
        if ((pos < len) && ((line[pos] == '-') || (line[pos] == '+'))) {
            negative = (line[pos] == '-');
            pos++;
        }
        while ((pos < len) && (line[pos] >= '0') && (line[pos] <= '9')) {
            if (mag >= 100000000000000000ULL) {
                overflow = 1;   /* 18+ digits: beyond any field's range, and int64 */
            } else {
                mag = (mag * 10U) + (uint64_t)(line[pos] - '0');
            }
            digits++;
            pos++;
        }
        if ((digits == 0) || ((pos < len) && (line[pos] != ','))) {
            res.status = CSV_ROW_NOT_INTEGER;
            res.field = field;
        } else {
            int64_t v = negative ? -(int64_t)mag : (int64_t)mag;
            if ((overflow != 0) || (v < min) || (v > max)) {
                res.status = CSV_ROW_RANGE;
                res.field = field;
            } else {
                out[field] = v;
                field++;
                if (pos >= len) {
                    done = 1;
                } else {
                    pos++;   /* the comma; a trailing one leaves an empty field */
                }
            }
        }
    }
    if ((res.status == CSV_ROW_OK) && (field != n_fields)) {
        res.status = CSV_ROW_FIELD_COUNT;
        res.field = field;
    }
    return res;
}
