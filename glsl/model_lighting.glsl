// The lecture's reflection model for many lights, shared by model.vert
// (flat and Gouraud shading) and model.frag (Phong shading), so the three
// interpolations evaluate the very same function.
// Twin: src/reference/model.rs (`shade`, `encode`), same names, same clamps,
// same order. The model is written out in src/model/params.rs; the blocks below
// are src/shader_interface/model_blocks.rs (`ObjectBlock`, `FrameBlock`, `LightBlock`).
//
// MUTANT_* macros are the conformance self-test's deliberately wrong
// variants (src/suite/conformance/mod.rs): each breaks one line the way a
// port could.
// UNGUARDED_* macros take one guard out again, for the stress suite's
// self-test (tests/stress.rs): it must fail on that guard's hazard.

const int MAX_LIGHTS = 32;

// What the scene analysis knows when it builds a pipeline
// (src/model/variant.rs, `Variant` and `FrameConstants`), so the JIT never
// sees a branch the scene cannot take. Each default reads the uniform blocks
// instead: the generic pipeline, which every specialized one must match bit
// for bit (tests/specialization.rs). SHADING is constant_id 0, in
// model.vert/.frag.
layout(constant_id = 1) const int LIGHT_COUNT = -1;   // -1: flags.w, or counts.x
layout(constant_id = 2) const int TRANSFER = -1;      // -1: counts.y
layout(constant_id = 3) const int ORTHOGRAPHIC = -1;  // -1: counts.z
layout(constant_id = 4) const int MODE = -1;          // -1: flags.x
layout(constant_id = 5) const int SPECULAR = 1;       // 0: k_s = 0 for every object drawn
layout(constant_id = 6) const int TEXTURED = 1;       // 0: untextured, texel = 1 exactly
layout(constant_id = 7) const int KINDS_KNOWN = 0;    // 1: the three masks hold
// Bit n describes the n-th light the object is lit by (its lightList entry),
// from its kind (src/shader_interface/light_kind.rs, `MASKS`; `Variant::of`).
layout(constant_id = 8) const int POSITIONAL = 0;     // a point or spot light
layout(constant_id = 9) const int SPOT = 0;           // a light with a cone (spot or directional spot)
layout(constant_id = 10) const int ATTENUATED = 0;    // its attenuation varies with distance
layout(constant_id = 11) const int LIST_IS_PREFIX = 0; // 1: lightList[n] = n, so no lookup is needed
layout(constant_id = 12) const int INFINITE_VIEWER = -1; // -1: counts.w

struct Light {
    vec4 position;       // view space; w = 0: directional, shining from xyz
    vec4 ambient;        // I_a
    vec4 diffuse;        // I_d
    vec4 specular;       // I_s
    vec4 attenuation;    // constant, linear, quadratic, power
    vec4 spotDirection;  // unit view-space direction; w = cos(cutoff)
    vec4 spotParams;     // x = exponent, y = 1 for a light with a cone (`LightKind`)
    vec4 halfDir;        // infinite viewer, directional light: normalize(L + (0,0,1)), from the CPU
};

layout(std140, set = 0, binding = 0) uniform Object {
    mat4 projection, modelview, normalMat;
    vec4 ambientColor;   // k_a
    vec4 diffuseColor;   // k_d
    vec4 specColor;      // k_s; w = shininess
    vec4 emissionColor;  // k_e
    ivec4 flags;         // x = mode (1 Blinn-Phong, 2 Phong), y = two-sided, z = draw index,
                         // w = entries of lightList that light this object, or -1: every light
    ivec4 lightList[MAX_LIGHTS / 4];  // the lights that can move this object's codes, 4 per ivec4
};

// Set 1: the material's diffuse texture (a 1x1 white one when it has none,
// so k_d * texel is k_d exactly). Linear values: the sRGB file was decoded
// on the CPU.
layout(set = 1, binding = 0) uniform sampler2D diffuseTexture;

layout(std140, set = 0, binding = 1) uniform Frame {
    ivec4 counts;        // x = light count, y = transfer (0 none, 1 gamma, 2 sRGB), z = orthographic,
                         // w = infinite viewer
    vec4 screen;         // x = screenGamma
    Light lights[MAX_LIGHTS];
};

// Guards against the hazards of the textbook formulas
// (../shared/notes/precision.md §2), twinned in src/reference/model.rs and
// src/reference/interval/mod.rs. Each is written so that an ordinary input
// takes the textbook operation unchanged, bit for bit (tests/guards.rs shows
// each unguarded formula failing on its hazard).

// normalize(v) is v·inversesqrt(dot(v, v)) (the spec's inherited formula):
// a zero vector gives 0·∞ = NaN — interpolated normals that cancel, the light
// or the eye at the fragment, L + V = 0 — and dot(v, v) leaves f32's range
// for |v| below 2⁻⁶³ or above 2⁶³. A zero (or NaN) vector stays zero, so it
// lights nothing; a tiny or huge one is first scaled by a power of two,
// which is exact; every other vector takes normalize() itself.
const float NORMALIZE_TINY = 8.6736174e-19;   // 2⁻⁶⁰
const float NORMALIZE_HUGE = 1.1529215e18;    // 2⁶⁰
vec3 safeNormalize(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m > 0.0)) {
        return vec3(0.0);
    }
    float scale = m < NORMALIZE_TINY ? 1.8446744e19 : (m > NORMALIZE_HUGE ? 5.421011e-20 : 1.0);  // 2⁶⁴, 2⁻⁶⁴
    return normalize(v * scale);
}

// pow(x, y) is exp2(y·log2 x), and GLSL.std.450 leaves pow(0, y ≤ 0)
// undefined: lavapipe returns 0, C and Rust 1. phongvk defines x⁰ = 1 for
// every x (shininess 0: the specular colour wherever the surface is lit)
// and 0^y = 0 for y > 0, and never calls pow with a zero base.
float safePow(float x, float y) {
#ifdef UNGUARDED_POW
    return pow(x, y);
#else
    return y == 0.0 ? 1.0 : (x > 0.0 ? pow(x, y) : 0.0);
#endif
}

// The light at or inside the surface: distance → 0 makes k.w / (k.z·d²)
// infinite, and lambertian = 0 times ∞ is NaN (0·x/0). A point light is a
// ball of radius 0.01 (Filament's 1 cm): the divisor is at least 10⁻⁴.
#ifdef UNGUARDED_ATTENUATION
const float ATTENUATION_DIVISOR_MIN = 0.0;  // max(d, 0) = d: the textbook divisor
#else
const float ATTENUATION_DIVISOR_MIN = 1.0e-4;
#endif

// The terminator: the lecture's specular term exists only where
// lambertian > 0, so it jumps from (N·H)^s to 0 where N·L crosses 0 — just
// where f32 and f64 may disagree on the sign of N·L. Over the last 2⁻¹⁶ of
// N·L the term ramps down to 0 instead, so a sign error δ moves it by at
// most 65536·δ·specular: with δ ≈ 3·10⁻⁷ (a dot of unit vectors), 2 % of
// the term where the hard edge moves all of it.
const float TERMINATOR_RAMP = 65536.0;

// The light at view-space point vertPos with unit normal `normal`, in two
// parts, so a texture can modulate k_d per pixel even where the lighting was
// evaluated per vertex:
//   colorLinear = light.other + (k_d * texel) * light.diffuse
// `diffuse` is the sum of att * spot * I_d * max(N.L, 0); `other` holds the
// emission, the ambient terms and the specular terms.
#ifdef DIAG
// Light 0's intermediates, written to float targets by the DIAG variant of
// model.frag so a failing pixel can be traced to the first operation that
// left its interval (src/suite/conformance/mod.rs, `diagnosis`; read by
// src/suite/tap_verdict.rs, `diagnose`).
vec3 diagViewDir, diagLightDir, diagHalfDir;
float diagLambertian, diagSpecAngle, diagSpecular, diagAttenuation;
#define DIAG_RECORD(name, value) if (j == 0) { name = value; }
#else
#define DIAG_RECORD(name, value)
#endif

struct Lit {
    vec3 other;
    vec3 diffuse;
};

Lit shade(vec3 vertPos, vec3 normal) {
    // An orthographic camera looks along -Z from everywhere.
    bool orthographic = ORTHOGRAPHIC >= 0 ? ORTHOGRAPHIC != 0 : counts.z != 0;
    // An infinite viewer (opt-in, OpenGL's LOCAL_VIEWER = false) sees along
    // +Z from everywhere, like an orthographic camera.
    bool infiniteViewer = INFINITE_VIEWER >= 0 ? INFINITE_VIEWER != 0 : counts.w != 0;
    vec3 viewDir = orthographic || infiniteViewer ? vec3(0.0, 0.0, 1.0) : safeNormalize(-vertPos);
    float shininess = specColor.w;
    Lit light = Lit(emissionColor.rgb, vec3(0.0));
#ifdef DIAG
    diagViewDir = viewDir;
    diagLightDir = diagHalfDir = vec3(0.0);
    diagLambertian = diagSpecAngle = diagSpecular = diagAttenuation = 0.0;
#endif
    // Only the lights that can move one of this object's codes (lightList);
    // with LIGHT_COUNT constant, the loop over them unrolls.
    bool listed = flags.w >= 0;
    int lightCount = LIGHT_COUNT >= 0 ? LIGHT_COUNT : (listed ? flags.w : counts.x);
    int mode = MODE >= 0 ? MODE : flags.x;
    for (int n = 0; n < lightCount; ++n) {
        int j = listed && LIST_IS_PREFIX == 0 ? lightList[n >> 2][n & 3] : n;
        bool positional = KINDS_KNOWN != 0 ? ((POSITIONAL >> n) & 1) != 0 : lights[j].position.w != 0.0;
        bool spot = KINDS_KNOWN != 0 ? ((SPOT >> n) & 1) != 0 : lights[j].spotParams.y != 0.0;
        // Without distance terms (k = (1, 0, 0, power)) the divisor is
        // k.x + 0·d + 0·d² = k.x exactly, so length() can be skipped.
        bool attenuated = KINDS_KNOWN != 0 ? ((ATTENUATED >> n) & 1) != 0 : true;
        vec3 lightDir;
        float attenuation;
        if (!positional) {
            lightDir = safeNormalize(lights[j].position.xyz);
            attenuation = lights[j].attenuation.w;
        } else if (!attenuated) {
            lightDir = safeNormalize(lights[j].position.xyz - vertPos);
            attenuation = lights[j].attenuation.w / max(lights[j].attenuation.x, ATTENUATION_DIVISOR_MIN);
        } else {
            lightDir = lights[j].position.xyz - vertPos;
            float distance = length(lightDir);
            lightDir = safeNormalize(lightDir);
            vec4 k = lights[j].attenuation;
#ifdef MUTANT_ATTENUATION_DISTANCE
            attenuation = k.w / max(k.x + k.y * distance + k.z * distance, ATTENUATION_DIVISOR_MIN);
#else
            attenuation = k.w / max(k.x + k.y * distance + k.z * distance * distance, ATTENUATION_DIVISOR_MIN);
#endif
        }
        if (spot) {
            float spotCos = dot(-lightDir, lights[j].spotDirection.xyz);
            float exponent = lights[j].spotParams.x;
            // exponent 0 is a flat cone (safePow: x⁰ = 1).
            float spot = safePow(max(spotCos, 0.0), exponent);
            attenuation *= spotCos >= lights[j].spotDirection.w ? spot : 0.0;
        }

#ifdef MUTANT_NO_CLAMP
        float lambertian = dot(lightDir, normal);
#else
        float lambertian = max(dot(lightDir, normal), 0.0);
#endif
        DIAG_RECORD(diagLightDir, lightDir)
        DIAG_RECORD(diagAttenuation, attenuation)
        DIAG_RECORD(diagLambertian, lambertian)
        float specular = 0.0;

        // SPECULAR = 0: k_s = 0, so the term below is 0 · … = 0 exactly.
        if (SPECULAR != 0 && lambertian > 0.0) {
            // this is blinn phong
            // With an infinite viewer a directional light's H is one
            // constant, computed once on the CPU.
            vec3 halfDir = infiniteViewer && !positional ? lights[j].halfDir.xyz
                                                         : safeNormalize(lightDir + viewDir);
            // Clamped to 1 as well: a dot of unit vectors may round above 1,
            // and (1 + 2⁻²³)^s grows without bound with the shininess s.
            float specAngle = clamp(dot(halfDir, normal), 0.0, 1.0);
            specular = safePow(specAngle, shininess);
            DIAG_RECORD(diagHalfDir, halfDir)
            DIAG_RECORD(diagSpecAngle, specAngle)

            // this is phong (for comparison)
            if (mode == 2) {
#ifdef MUTANT_REFLECT_SIGN
                vec3 reflectDir = reflect(lightDir, normal);
#else
                vec3 reflectDir = reflect(-lightDir, normal);
#endif
                specAngle = clamp(dot(reflectDir, viewDir), 0.0, 1.0);
                // note that the exponent is different here
#ifdef MUTANT_EXPONENT
                specular = safePow(specAngle, shininess);
#else
                specular = safePow(specAngle, shininess/4.0);
#endif
                DIAG_RECORD(diagSpecAngle, specAngle)
            }
            specular *= min(lambertian * TERMINATOR_RAMP, 1.0);
        }
        DIAG_RECORD(diagSpecular, specular)
        if (SPECULAR != 0) {
            light.other += ambientColor.rgb * lights[j].ambient.rgb +
                specColor.rgb * specular * lights[j].specular.rgb * attenuation;
        } else {
            light.other += ambientColor.rgb * lights[j].ambient.rgb;
        }
        light.diffuse += lambertian * lights[j].diffuse.rgb * attenuation;
    }
    return light;
}

// The output transfer: the lecture's gamma, or the exact sRGB curve, or none
// (float output, or an _SRGB target that encodes on store).
//
// Intensities far above 1 (HDR, up to 10³¹ here) stay finite through the
// transfer (both curves grow slower than c). A display transfer (gamma, the
// sRGB curve) is clamped per channel after it, exactly as the UNORM store
// clamps, so the codes are the same and a float target sees them too; with
// none (linear float output, or an _SRGB target, which clamps) the HDR
// values are kept. Clamping before the transfer would cost determinism:
// pow(1, 1/2.2) may be 1 − 3·10⁻⁷ (log2's 2⁻²¹ absolute error), code 254
// where a saturated channel is surely 255.
vec3 encode(vec3 colorLinear) {
    // Every term is ≥ 0, but interpolation may undershoot 0 by a rounding
    // (Gouraud's plane equations on tiny positive vertex values: −5·10⁻³⁸,
    // found by the stress suite), and pow of a negative number is NaN.
    // Exact for every c ≥ 0.
#ifndef UNGUARDED_NEGATIVE
    colorLinear = max(colorLinear, vec3(0.0));
#endif
    int transfer = TRANSFER >= 0 ? TRANSFER : counts.y;
    if (transfer == 1) {
#ifdef MUTANT_GAMMA_TWICE
        return min(pow(pow(colorLinear, vec3(1.0/screen.x)), vec3(1.0/screen.x)), vec3(1.0));
#else
        return min(pow(colorLinear, vec3(1.0/screen.x)), vec3(1.0));
#endif
    }
    if (transfer == 2) {
        vec3 low = 12.92 * colorLinear;
        vec3 high = 1.055 * pow(colorLinear, vec3(1.0/2.4)) - 0.055;
        // mix() with a bool vector selects exactly (OpSelect), no blending.
        return min(mix(low, high, greaterThanEqual(colorLinear, vec3(0.0031308))), vec3(1.0));
    }
    return colorLinear;
}
