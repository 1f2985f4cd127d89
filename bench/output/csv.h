#pragma once

// Writing CSV as the harness does: comma-separated, a field quoted only when it holds a comma,
// quote or line break (RFC 4180), rows ending in '\n'. Reading is bench/output/csv_table.h.

#include <string>

namespace ecaif::bench {

// Returns `text` as one CSV field: unchanged, or in double quotes with inner quotes doubled
// when it holds a comma, quote, '\n' or '\r'.
std::string CsvField(const std::string& text);

// Returns `value` printed with "%.*g" at `precision` significant digits (e.g. 1e-05, 0.25):
// the same text for the same double on every machine that prints IEEE doubles correctly.
std::string CsvNumber(double value, int precision);

}  // namespace ecaif::bench
