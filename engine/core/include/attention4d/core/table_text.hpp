// Text of the tables we write (CSV): numbers as the shortest %g text that reads back to the same
// double — a table's numbers survive a round trip exactly (a resumed run replays them bit for
// bit) — and fields quoted only when they must be (RFC 4180).
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace a4d {

std::string shortest_decimal(double value);
// The 10 significant digits of the summary tables (fixations.csv, aoi_metrics.csv and the study's
// group tables); "" (none) when the value is not finite.
std::string ten_digit_decimal(double value);

std::string csv_field(const std::string& text);

// The next record of a table csv_field wrote (quoted fields may hold commas, quotes and line
// breaks), its fields unquoted; false at the end. A record's trailing carriage return is dropped.
bool read_csv_record(std::istream& in, std::vector<std::string>& fields);

}  // namespace a4d
