/* SPDX-License-Identifier: Apache-2.0 */
/* csv_row.h — strict parsing of one CSV row of integers (cabsusp-ctl's input).
 * Integer fields only, comma separated, no spaces, an optional trailing CR. */
#ifndef CSV_ROW_H
#define CSV_ROW_H

#include <stddef.h>
#include <stdint.h>

typedef enum {
    CSV_ROW_OK = 0,
    CSV_ROW_FIELD_COUNT,   /* not the expected number of fields   */
    CSV_ROW_NOT_INTEGER,   /* a field is empty or not an integer   */
    CSV_ROW_RANGE          /* a field outside [min, max]           */
} csv_row_status_t;

typedef struct {
    csv_row_status_t status;
    uint32_t field;        /* 0-based index of the offending field */
} csv_row_result_t;

/* Parse line (NUL-terminated, without or with its newline) into n_fields integers in
 * [min, max] each. Values written to out[] up to the first error. */
csv_row_result_t csv_row_parse(const char *line, uint32_t n_fields, int64_t min,
                               int64_t max, int64_t out[]);

/* True when line equals header, ignoring a trailing "\n" or "\r\n". */
int csv_row_is_header(const char *line, const char *header);

#endif /* CSV_ROW_H */
