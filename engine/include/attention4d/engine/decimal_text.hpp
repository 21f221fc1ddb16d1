// Numbers in the text tables we write: the shortest %g text that reads back to the same double,
// so a table's numbers survive a round trip exactly (a resumed run replays them bit for bit).
#pragma once

#include <string>

namespace a4d {

std::string shortest_decimal(double value);

}  // namespace a4d
