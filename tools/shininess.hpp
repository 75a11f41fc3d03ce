// A material's Blinn-Phong exponent, from what a file states: the exponent
// itself (AI_MATKEY_SHININESS), or a glTF roughness or glossiness factor
// converted by matching the normalized distributions' peaks
// (docs/materials.md §2). Pure functions: no assimp here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace glint::tools {

// Where a material's exponent came from.
enum class ShininessSource : std::uint8_t {
  none,        // the file states nothing usable: the tool's --shininess default applies
  stated,      // AI_MATKEY_SHININESS, > 0 (OBJ Ns, Collada <shininess>, glTF 1.0 "shininess", FBX ...)
  roughness,   // glTF 2.0 metallic-roughness: pbrMetallicRoughness.roughnessFactor
  glossiness,  // glTF 2.0 KHR_materials_pbrSpecularGlossiness: glossinessFactor
};

inline const char* to_string(ShininessSource s) {
  switch (s) {
    case ShininessSource::stated: return "stated";
    case ShininessSource::roughness: return "roughness";
    case ShininessSource::glossiness: return "glossiness";
    case ShininessSource::none: break;
  }
  return "none";
}

// docs/materials.md §3: roughness below this is raised to it (a perfect
// mirror, roughness 0, has no finite exponent; 0.045 is the floor Filament's
// shaders apply in single precision), which caps the exponent at 4.9e5.
inline constexpr double kMinRoughness = 0.045;
// docs/materials.md §3: exponents below 1 are raised to 1; the spot of
// (n.h)^1 at cutoff 1/255 already has a radius of 89.8 degrees.
inline constexpr double kMinConvertedShininess = 1.0;

// The Blinn-Phong exponent whose normalized distribution (n + 2)/(2 pi)
// cos^n has the peak of GGX's (and Beckmann's) 1/(pi alpha^2), with glTF's
// alpha = roughness^2: n = 2 / alpha^2 - 2 (docs/materials.md §2). The
// roughness is clamped to [kMinRoughness, 1] first and the exponent raised
// to kMinConvertedShininess; NaN gives NaN (the caller treats it as unstated).
inline double shininess_from_roughness(double roughness) {
  if (std::isnan(roughness)) return roughness;
  const double r = std::clamp(roughness, kMinRoughness, 1.0);
  const double alpha = r * r;
  return std::max(2.0 / (alpha * alpha) - 2.0, kMinConvertedShininess);
}

// KHR_materials_pbrSpecularGlossiness: roughness = 1 - glossiness.
inline double shininess_from_glossiness(double glossiness) { return shininess_from_roughness(1.0 - glossiness); }

}  // namespace glint::tools
