#version 450
#extension GL_GOOGLE_include_directive : require
// The full model's vertex shader: the lecture's vertex shader, plus lighting
// per vertex for flat and Gouraud shading (SHADING 0 and 1).
// Twin: src/reference/model.rs (`model_vert`).

layout(constant_id = 0) const int SHADING = 2;  // 0 flat, 1 Gouraud, 2 Phong

#include "model_lighting.glsl"

layout(location = 0) in vec3 inputPosition;
layout(location = 1) in vec2 inputTexCoord;
layout(location = 2) in vec3 inputNormal;

layout(location = 0) out vec3 normalInterp;
layout(location = 1) out vec3 vertPos;
// Gouraud: interpolated. Flat: the provoking (first) vertex's value for the
// whole triangle. The back colour is the normal flipped, for two-sided lighting.
layout(location = 2) out vec3 gouraudFront;
layout(location = 3) out vec3 gouraudBack;
layout(location = 4) flat out vec3 flatFront;
layout(location = 5) flat out vec3 flatBack;

void main(){
    gl_Position = projection * modelview * vec4(inputPosition, 1.0);
    vec4 vertPos4 = modelview * vec4(inputPosition, 1.0);
    vertPos = vec3(vertPos4) / vertPos4.w;
    normalInterp = vec3(normalMat * vec4(inputNormal, 0.0));
    gouraudFront = vec3(0.0);
    gouraudBack = vec3(0.0);
    if (SHADING != 2) {
        vec3 normal = normalize(normalInterp);
        gouraudFront = shade(vertPos, normal);
        gouraudBack = flags.y != 0 ? shade(vertPos, -normal) : gouraudFront;
    }
    flatFront = gouraudFront;
    flatBack = gouraudBack;
}
