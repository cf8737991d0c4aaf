// Little-endian loads and stores for the wire formats. memcpy keeps them alignment-safe and the
// compiler turns them into single moves on x86 and ARM.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace axis::wire {

inline uint16_t u16(const uint8_t* p) {
    return uint16_t(p[0] | (p[1] << 8));
}
inline uint32_t u32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
inline float f32(const uint8_t* p) {
    uint32_t bits = u32(p);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

inline void put_u16(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
    p[2] = uint8_t(v >> 16);
    p[3] = uint8_t(v >> 24);
}
inline void put_f32(uint8_t* p, float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(p, bits);
}

// GCC inlines a memcpy whose size it can bound as `rep movsq`, several times slower than the
// library's vector copy for the 1-5 KB of a frame; calling through this pointer keeps the call.
inline void* (*const volatile bulk_copy)(void*, const void*, size_t) = std::memcpy;

// Float runs: a straight copy on little-endian hosts, per-value swaps elsewhere.
inline void load_floats(const uint8_t* p, float* out, size_t count) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    bulk_copy(out, p, count * 4);
#else
    for (size_t i = 0; i < count; ++i) {
        out[i] = f32(p + 4 * i);
    }
#endif
}
inline void store_floats(uint8_t* p, const float* in, size_t count) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    bulk_copy(p, in, count * 4);
#else
    for (size_t i = 0; i < count; ++i) {
        put_f32(p + 4 * i, in[i]);
    }
#endif
}

// Grows `out` by n zero bytes and returns a pointer to them.
inline uint8_t* grow(std::vector<uint8_t>& out, size_t n) {
    size_t at = out.size();
    out.resize(at + n);
    return out.data() + at;
}

} // namespace axis::wire
