#version 450
#extension GL_GOOGLE_include_directive : require
// phongvk-variant: TAPS
// phongvk-variant: TAPS PRIMITIVE_ID
// phongvk-variant: DIAG
// phongvk-variant: DIAG MUTANT_EXPONENT
// phongvk-variant: DIAG MUTANT_NO_NORMALIZE
// phongvk-variant: DIAG MUTANT_REFLECT_SIGN
// phongvk-variant: DIAG MUTANT_MODELVIEW_NORMALS
// phongvk-variant: DIAG MUTANT_NO_CLAMP
// phongvk-variant: DIAG MUTANT_GAMMA_TWICE
// phongvk-variant: DIAG MUTANT_ATTENUATION_DISTANCE
// phongvk-variant: TAPS MUTANT_EXPONENT
// phongvk-variant: TAPS MUTANT_NO_NORMALIZE
// phongvk-variant: TAPS MUTANT_REFLECT_SIGN
// phongvk-variant: TAPS MUTANT_MODELVIEW_NORMALS
// phongvk-variant: TAPS MUTANT_NO_CLAMP
// phongvk-variant: TAPS MUTANT_GAMMA_TWICE
// phongvk-variant: TAPS MUTANT_ATTENUATION_DISTANCE
// phongvk-variant: TAPS UNGUARDED_POW
// phongvk-variant: TAPS UNGUARDED_ATTENUATION
// phongvk-variant: TAPS UNGUARDED_NEGATIVE
// The full model's fragment shader: Phong shading evaluates the model here;
// flat and Gouraud only encode the colour the vertex shader computed.
// Twin: src/reference/model.rs (`shade` for Phong shading, `Lit::color_linear`,
// `encode`), applied per pixel by src/suite/tap_verdict.rs (`check_model`).
// All floats are highp, for the reason given at the top of lecture.frag.

layout(constant_id = 0) const int SHADING = 2;  // 0 flat, 1 Gouraud, 2 Phong

#include "model_lighting.glsl"

layout(location = 0) in vec3 normalInterp;
layout(location = 1) in vec3 vertPos;
layout(location = 2) in vec2 texCoord;
layout(location = 3) in vec3 gouraudOtherFront;
layout(location = 4) in vec3 gouraudDiffuseFront;
layout(location = 5) in vec3 gouraudOtherBack;
layout(location = 6) in vec3 gouraudDiffuseBack;
layout(location = 7) flat in vec3 flatOtherFront;
layout(location = 8) flat in vec3 flatDiffuseFront;
layout(location = 9) flat in vec3 flatOtherBack;
layout(location = 10) flat in vec3 flatDiffuseBack;
#if defined(PRIMITIVE_ID)
// The taps as they were read before the flat integer below: gl_PrimitiveID,
// which needs geometryShader. Kept only as the witness that both name the
// same triangle (tests/taps_stream.rs), with the plain model.vert.
#define TAP_PRIMITIVE uint(gl_PrimitiveID)
#elif defined(TAPS) || defined(DIAG)
// The fragment's triangle in the draw, from the taps' vertex stream
// (model.vert says how).
layout(location = 11) flat in uint tapPrimitive;
#define TAP_PRIMITIVE tapPrimitive
#endif

layout(location = 0) out vec4 fragColor;
#ifdef TAPS
layout(location = 1) out vec4 tapColorLinear;
layout(location = 2) out vec4 tapVertPos;
layout(location = 3) out vec4 tapNormalInterp;
layout(location = 4) out vec4 tapTexCoord;
#endif
#ifdef DIAG
layout(location = 1) out vec4 diagN;      // the normal shade() used; lambertian of light 0
layout(location = 2) out vec4 diagL;      // lightDir; specular
layout(location = 3) out vec4 diagV;      // viewDir; specAngle
layout(location = 4) out vec4 diagH;      // halfDir; attenuation
layout(location = 5) out vec4 diagColor;  // colorLinear; primitive + 1 (0 = not covered)
#endif

void main() {
    // Two-sided lighting: the back of a surface is lit as if its normal
    // pointed the other way.
#ifdef DIAG
    diagN = vec4(0.0);
#endif
    bool back = flags.y != 0 && !gl_FrontFacing;
    Lit light;
    if (SHADING == 2) {
#ifdef MUTANT_NO_NORMALIZE
        vec3 normal = normalInterp;
#else
        vec3 normal = safeNormalize(normalInterp);
#endif
        light = shade(vertPos, back ? -normal : normal);
#ifdef DIAG
        diagN = vec4(back ? -normal : normal, diagLambertian);
#endif
    } else if (SHADING == 1) {
        light = back ? Lit(gouraudOtherBack, gouraudDiffuseBack) : Lit(gouraudOtherFront, gouraudDiffuseFront);
    } else {
        light = back ? Lit(flatOtherBack, flatDiffuseBack) : Lit(flatOtherFront, flatDiffuseFront);
    }
    // TEXTURED = 0: the material has no texture; the 1x1 white one would give 1 exactly.
    vec3 texel = TEXTURED != 0 ? texture(diffuseTexture, texCoord).rgb : vec3(1.0);
    vec3 colorLinear = light.other + (diffuseColor.rgb * texel) * light.diffuse;
    fragColor = vec4(encode(colorLinear), 1.0);
#ifdef TAPS
    // w carries what the cross-check needs to find the pixel's draw,
    // triangle and side: the draw index, primitive + 1 (0 = not covered,
    // the clear value) and gl_FrontFacing.
    tapColorLinear = vec4(colorLinear, float(flags.z));
    tapVertPos = vec4(vertPos, float(TAP_PRIMITIVE + 1u));
    tapNormalInterp = vec4(normalInterp, gl_FrontFacing ? 1.0 : 0.0);
    // The level of detail the sampler used (x: after clamping to the levels).
    tapTexCoord = vec4(texCoord, textureQueryLod(diffuseTexture, texCoord).x, 1.0);
#endif
#ifdef DIAG
    diagL = vec4(diagLightDir, diagSpecular);
    diagV = vec4(diagViewDir, diagSpecAngle);
    diagH = vec4(diagHalfDir, diagAttenuation);
    diagColor = vec4(colorLinear, float(TAP_PRIMITIVE + 1u));
#endif
}
