#version 450
#extension GL_GOOGLE_include_directive : require
// A minimal complete port of phongvk's model: the fragment stage. Phong
// shading lights each fragment; the texture modulates k_d only.

layout(constant_id = 0) const int SHADING = 2;  // 0 flat, 1 Gouraud, 2 Phong

#include "lighting.glsl"

layout(set = 1, binding = 0) uniform sampler2D diffuseTexture;  // 1x1 white without a texture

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

layout(location = 0) out vec4 fragColor;

void main() {
    bool back = flags.y != 0 && !gl_FrontFacing;
    Lit lit;
    if (SHADING == 2) {
        vec3 n = normalize(normalInterp);
        lit = shade(vertPos, back ? -n : n);
    } else if (SHADING == 1) {
        lit = back ? Lit(gouraudOtherBack, gouraudDiffuseBack) : Lit(gouraudOtherFront, gouraudDiffuseFront);
    } else {
        lit = back ? Lit(flatOtherBack, flatDiffuseBack) : Lit(flatOtherFront, flatDiffuseFront);
    }
    vec3 texel = texture(diffuseTexture, texCoord).rgb;
    fragColor = vec4(encode(lit.other + diffuseColor.rgb * texel * lit.diffuse), 1.0);
}
