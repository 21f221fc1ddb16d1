// Enums as the words the output files use for them. Each enum lists its names once, in an
// EnumNames specialization beside it; to_string and from_string read that one list, so a file
// written with one is read back with the other.
#pragma once

#include <optional>
#include <string_view>

namespace a4d {

// Specialize with `static constexpr std::pair<Enum, const char*> names[] = {{Enum::a, "a"}, …};`.
template <class Enum>
struct EnumNames;

// The value's name; "unknown" for a value the list lacks (a cast from a number).
template <class Enum>
const char* enum_name(Enum value) {
    for (const auto& [e, name] : EnumNames<Enum>::names)
        if (e == value) return name;
    return "unknown";
}

// The value a name stands for; none for a name the list lacks.
template <class Enum>
std::optional<Enum> from_string(std::string_view text) {
    for (const auto& [e, name] : EnumNames<Enum>::names)
        if (text == name) return e;
    return std::nullopt;
}

}  // namespace a4d
