// Lets one header declare a struct for both GLSL (std430) and C++. In C++ the GLSL vector and
// matrix names map to plain arrays of the same size and alignment, so a struct written here
// has the same bytes on both sides; static_asserts in the C++ code pin the sizes.
#ifndef A4D_SHARED_TYPES_H
#define A4D_SHARED_TYPES_H

#ifdef __cplusplus
#include <cstdint>
namespace a4d::gpu {
using uint = std::uint32_t;
struct alignas(16) vec4 { float x, y, z, w; };
struct alignas(8) vec2 { float x, y; };
struct alignas(16) mat4 { float m[16]; };  // column-major, as GLSL
}  // namespace a4d::gpu
#define A4D_GPU_NAMESPACE_BEGIN namespace a4d::gpu {
#define A4D_GPU_NAMESPACE_END }
#define A4D_CONST(type, name, value) inline constexpr type name = value;
#else
#define A4D_GPU_NAMESPACE_BEGIN
#define A4D_GPU_NAMESPACE_END
#define A4D_CONST(type, name, value) const type name = value;
#endif

#endif
