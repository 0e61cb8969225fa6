#version 450
// phongvk-variant: TAPS
// The lecture's fragment shader (slide "Fragment shader"), ported to Vulkan GLSL.
// Twin: src/reference/fragment.rs (`lecture_frag`), same names, same clamps,
// same order.
//
// `precision mediump float;` is deliberately dropped, so every float is highp
// (fp32). glslang would turn mediump into RelaxedPrecision, which lets a driver
// compute in fp16 with a log2 error of 2^-7: pow(specAngle, shininess) could
// then be off by a factor 2^(shininess/128) and no useful bound on the image
// would be left to test. lavapipe ignores RelaxedPrecision anyway, so keeping
// it would only make the result differ between drivers, never make it faster
// here.
//
// The lecture's `const` values are parameters in the `Lecture` block; their
// defaults (src/lecture/lighting.rs) are the lecture's constants.
//
// The TAPS variant (compiled by build.rs with -DTAPS) also writes the exact
// fragment inputs and the unquantised colour to float attachments, so the
// cross-check can evaluate the Rust reference on the GPU's own inputs.

layout(location = 0) in vec3 normalInterp;
layout(location = 1) in vec3 vertPos;

layout(std140, set = 0, binding = 0) uniform Lecture {
    mat4 projection, modelview, normalMat;
    vec3 lightPos;      float lightPower;
    vec3 lightColor;    float shininess;
    vec3 ambientColor;  float screenGamma;
    vec3 diffuseColor;  int mode;
    vec3 specColor;
};

layout(location = 0) out vec4 fragColor;
#ifdef TAPS
layout(location = 1) out vec4 tapColor;
layout(location = 2) out vec4 tapVertPos;
layout(location = 3) out vec4 tapNormalInterp;
#endif

void main() {

    vec3 normal = normalize(normalInterp);
    vec3 lightDir = lightPos - vertPos;
    float distance = length(lightDir);
    distance = distance * distance;
    lightDir = normalize(lightDir);

    float lambertian = max(dot(lightDir, normal), 0.0);
    float specular = 0.0;

    if (lambertian > 0.0) {

        vec3 viewDir = normalize(-vertPos);

        // this is blinn phong
        vec3 halfDir = normalize(lightDir + viewDir);
        float specAngle = max(dot(halfDir, normal), 0.0);
        specular = pow(specAngle, shininess);

        // this is phong (for comparison)
        if (mode == 2) {
            vec3 reflectDir = reflect(-lightDir, normal);
            specAngle = max(dot(reflectDir, viewDir), 0.0);
            // note that the exponent is different here
            specular = pow(specAngle, shininess/4.0);
        }
    }
    vec3 colorLinear = ambientColor +
        diffuseColor * lambertian * lightColor * lightPower / distance +
        specColor * specular * lightColor * lightPower / distance;
    // apply gamma correction (assume ambientColor, diffuseColor and specColor
    // have been linearized, i.e. have no gamma correction in them)
    vec3 colorGammaCorrected = pow(colorLinear, vec3(1.0/screenGamma));
    // use the gamma corrected color in the fragment
    fragColor = vec4(colorGammaCorrected, 1.0);
#ifdef TAPS
    tapColor = fragColor;
    // w = 1 marks the pixel as covered: the attachment is cleared to w = 0.
    tapVertPos = vec4(vertPos, 1.0);
    tapNormalInterp = vec4(normalInterp, 1.0);
#endif
}
