#version 450
// The benchmark's floor: the model's geometry and vertex shader with no
// lighting at all, so its time is the rasterizer's own cost on the machine.
// The inputs of model.frag are declared (and interpolated, as there) so the
// vertex shader's outputs all have a consumer, but none is read.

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
    fragColor = vec4(1.0, 0.0, 0.0, 1.0);
}
