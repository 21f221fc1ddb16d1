// Text of the tables we write (CSV): numbers as the shortest %g text that reads back to the same
// double — a table's numbers survive a round trip exactly (a resumed run replays them bit for
// bit) — and fields quoted only when they must be (RFC 4180).
#pragma once

#include <string>

namespace a4d {

std::string shortest_decimal(double value);

std::string csv_field(const std::string& text);

}  // namespace a4d
