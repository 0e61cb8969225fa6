#version 450
// A student's port of the lecture's fragment shader to Vulkan GLSL:
// `varying` became `in`, `gl_FragColor` an `out vec4`, the `const`s the
// `Lecture` block's members. `precision mediump float;` is dropped (every
// float highp), as phongvk's own port does (glsl/lecture.frag says why).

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
}
