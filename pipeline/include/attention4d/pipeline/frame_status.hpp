// What became of a scene frame, as tracking.csv's status column says it.
#pragma once

#include <utility>

#include "attention4d/core/enum_names.hpp"

namespace a4d {

enum class FrameStatus {
    tracked,      // its pose was found
    lost,         // tried, not found
    blank,        // nothing to see (black, white or flat: a covered lens); not tried
    not_located,  // before the first pose was known (no anchor tags seen yet)
    undecodable,  // the decoder gave no picture
};
template <>
struct EnumNames<FrameStatus> {
    static constexpr std::pair<FrameStatus, const char*> names[] = {{FrameStatus::tracked, "tracked"},
                                                                    {FrameStatus::lost, "lost"},
                                                                    {FrameStatus::blank, "blank"},
                                                                    {FrameStatus::not_located, "not_located"},
                                                                    {FrameStatus::undecodable, "undecodable"}};
};
inline const char* to_string(FrameStatus status) { return enum_name(status); }

}  // namespace a4d
