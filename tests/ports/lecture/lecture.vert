#version 450
// A student's port of the lecture's vertex shader to Vulkan GLSL, as the
// manual's "Testing your own shaders" describes: `attribute` became
// `layout(location = N) in`, `varying` became `out`, and the loose uniforms
// moved into the `Lecture` block at set 0, binding 0.

layout(location = 0) in vec3 inputPosition;
layout(location = 1) in vec2 inputTexCoord;
layout(location = 2) in vec3 inputNormal;

layout(std140, set = 0, binding = 0) uniform Lecture {
    mat4 projection, modelview, normalMat;
    vec3 lightPos;      float lightPower;
    vec3 lightColor;    float shininess;
    vec3 ambientColor;  float screenGamma;
    vec3 diffuseColor;  int mode;
    vec3 specColor;
};

layout(location = 0) out vec3 normalInterp;
layout(location = 1) out vec3 vertPos;

void main(){
    gl_Position = projection * modelview * vec4(inputPosition, 1.0);
    vec4 vertPos4 = modelview * vec4(inputPosition, 1.0);
    vertPos = vec3(vertPos4) / vertPos4.w;
    normalInterp = vec3(normalMat * vec4(inputNormal, 0.0));
}
