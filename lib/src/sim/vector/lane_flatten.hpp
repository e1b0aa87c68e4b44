#pragma once
// UCHOSMA_LANE_FLATTEN, for the SIMD kernels (lane_kernels.cpp, sigma_lanes.cpp): every call into
// the models is inlined into the kernel — an xsimd batch passed to a function that is not inlined
// goes through memory (it is a class type), which cost the generic kernel ~25 % against the
// hand-written one it replaced. Not under AddressSanitizer, where the flattened, instrumented
// kernel takes GCC a quarter of an hour to compile.
#if defined(__SANITIZE_ADDRESS__)
#define UCHOSMA_LANE_FLATTEN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UCHOSMA_LANE_FLATTEN
#endif
#endif
#ifndef UCHOSMA_LANE_FLATTEN
#define UCHOSMA_LANE_FLATTEN [[gnu::flatten]]
#endif
