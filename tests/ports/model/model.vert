#version 450
#extension GL_GOOGLE_include_directive : require
// A minimal complete port of phongvk's model: the vertex stage. Flat and
// Gouraud shading light each vertex here; Phong passes the normal on.

layout(constant_id = 0) const int SHADING = 2;  // 0 flat, 1 Gouraud, 2 Phong

#include "lighting.glsl"

layout(location = 0) in vec3 inputPosition;
layout(location = 1) in vec2 inputTexCoord;
layout(location = 2) in vec3 inputNormal;

layout(location = 0) out vec3 normalInterp;
layout(location = 1) out vec3 vertPos;
layout(location = 2) out vec2 texCoord;
layout(location = 3) out vec3 gouraudOtherFront;
layout(location = 4) out vec3 gouraudDiffuseFront;
layout(location = 5) out vec3 gouraudOtherBack;
layout(location = 6) out vec3 gouraudDiffuseBack;
layout(location = 7) flat out vec3 flatOtherFront;
layout(location = 8) flat out vec3 flatDiffuseFront;
layout(location = 9) flat out vec3 flatOtherBack;
layout(location = 10) flat out vec3 flatDiffuseBack;

void main() {
    gl_Position = projection * modelview * vec4(inputPosition, 1.0);
    vec4 p = modelview * vec4(inputPosition, 1.0);
    vertPos = p.xyz / p.w;
    normalInterp = vec3(normalMat * vec4(inputNormal, 0.0));
    texCoord = inputTexCoord;
    Lit front = Lit(vec3(0.0), vec3(0.0));
    Lit back = front;
    if (SHADING != 2) {
        vec3 n = normalize(normalInterp);
        front = shade(vertPos, n);
        back = flags.y != 0 ? shade(vertPos, -n) : front;
    }
    gouraudOtherFront = front.other;
    gouraudDiffuseFront = front.diffuse;
    gouraudOtherBack = back.other;
    gouraudDiffuseBack = back.diffuse;
    // Flat shading: the provoking (first) vertex's values, which phongvk's
    // mesh gives the face normal.
    flatOtherFront = front.other;
    flatDiffuseFront = front.diffuse;
    flatOtherBack = back.other;
    flatDiffuseBack = back.diffuse;
}
