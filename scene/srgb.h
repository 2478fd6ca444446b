#pragma once
// The sRGB transfer functions on [0, 1]: photos and vertex colours are sRGB, all colour
// arithmetic is done in linear RGB.

namespace utx::scene {

float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace utx::scene
