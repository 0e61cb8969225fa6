#version 450
#extension GL_GOOGLE_include_directive : require
// phongvk-variant: TAPS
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
layout(location = 2) out vec2 texCoord;
// Gouraud: interpolated. Flat: the provoking (first) vertex's value for the
// whole triangle. "Back" is lit with the normal flipped, for two-sided lighting.
layout(location = 3) out vec3 gouraudOtherFront;
layout(location = 4) out vec3 gouraudDiffuseFront;
layout(location = 5) out vec3 gouraudOtherBack;
layout(location = 6) out vec3 gouraudDiffuseBack;
layout(location = 7) flat out vec3 flatOtherFront;
layout(location = 8) flat out vec3 flatDiffuseFront;
layout(location = 9) flat out vec3 flatOtherBack;
layout(location = 10) flat out vec3 flatDiffuseBack;
#ifdef TAPS
// The taps (and the diagnosis beside them) name each fragment's triangle.
// gl_PrimitiveID would, but a fragment shader may read it only where the
// device has geometryShader (or tessellationShader), which SwiftShader,
// MoltenVK and many mobile GPUs lack. A flat integer works on every Vulkan
// device: the taps' vertex stream gives every triangle its own three
// vertices, 3t, 3t + 1 and 3t + 2 (src/model/uploads.rs, `Stream::Unwelded`),
// so the provoking (first) vertex's gl_VertexIndex / 3 is t, the triangle's
// index in the draw -- what gl_PrimitiveID counts.
layout(location = 11) flat out uint tapPrimitive;
#endif

void main(){
    gl_Position = projection * modelview * vec4(inputPosition, 1.0);
    vec4 vertPos4 = modelview * vec4(inputPosition, 1.0);
    vertPos = vec3(vertPos4) / vertPos4.w;
#ifdef MUTANT_MODELVIEW_NORMALS
    normalInterp = vec3(modelview * vec4(inputNormal, 0.0));
#else
    normalInterp = vec3(normalMat * vec4(inputNormal, 0.0));
#endif
    texCoord = inputTexCoord;
    Lit front = Lit(vec3(0.0), vec3(0.0));
    Lit back = front;
    if (SHADING != 2) {
        vec3 normal = safeNormalize(normalInterp);
        front = shade(vertPos, normal);
        back = flags.y != 0 ? shade(vertPos, -normal) : front;
    }
    gouraudOtherFront = front.other;
    gouraudDiffuseFront = front.diffuse;
    gouraudOtherBack = back.other;
    gouraudDiffuseBack = back.diffuse;
    flatOtherFront = front.other;
    flatDiffuseFront = front.diffuse;
    flatOtherBack = back.other;
    flatDiffuseBack = back.diffuse;
#ifdef TAPS
    tapPrimitive = uint(gl_VertexIndex) / 3u;
#endif
}
