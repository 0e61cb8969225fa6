#version 450
#extension GL_GOOGLE_include_directive : require
// phongvk-variant: TAPS
// The full model's fragment shader: Phong shading evaluates the model here;
// flat and Gouraud only encode the colour the vertex shader computed.
// Twin: src/reference/model.rs (`model_frag`).
// All floats are highp, for the reason given at the top of lecture.frag.

layout(constant_id = 0) const int SHADING = 2;  // 0 flat, 1 Gouraud, 2 Phong

#include "model_lighting.glsl"

layout(location = 0) in vec3 normalInterp;
layout(location = 1) in vec3 vertPos;
layout(location = 2) in vec3 gouraudFront;
layout(location = 3) in vec3 gouraudBack;
layout(location = 4) flat in vec3 flatFront;
layout(location = 5) flat in vec3 flatBack;

layout(location = 0) out vec4 fragColor;
#ifdef TAPS
layout(location = 1) out vec4 tapColorLinear;
layout(location = 2) out vec4 tapVertPos;
layout(location = 3) out vec4 tapNormalInterp;
#endif

void main() {
    // Two-sided lighting: the back of a surface is lit as if its normal
    // pointed the other way.
    bool back = flags.y != 0 && !gl_FrontFacing;
    vec3 colorLinear;
    if (SHADING == 2) {
        vec3 normal = normalize(normalInterp);
        colorLinear = shade(vertPos, back ? -normal : normal);
    } else if (SHADING == 1) {
        colorLinear = back ? gouraudBack : gouraudFront;
    } else {
        colorLinear = back ? flatBack : flatFront;
    }
    fragColor = vec4(encode(colorLinear), 1.0);
#ifdef TAPS
    // w carries what the cross-check needs to find the pixel's draw,
    // triangle and side: the draw index, primitive + 1 (0 = not covered,
    // the clear value) and gl_FrontFacing.
    tapColorLinear = vec4(colorLinear, float(flags.z));
    tapVertPos = vec4(vertPos, float(gl_PrimitiveID + 1));
    tapNormalInterp = vec4(normalInterp, gl_FrontFacing ? 1.0 : 0.0);
#endif
}
