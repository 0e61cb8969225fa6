// The lecture's reflection model for many lights, shared by model.vert
// (flat and Gouraud shading) and model.frag (Phong shading), so the three
// interpolations evaluate the very same function.
// Twin: src/reference/model.rs (`shade`, `encode`), same names, same clamps,
// same order. The model is written out in src/model.rs.
//
// MUTANT_* macros are the conformance self-test's deliberately wrong
// variants (src/conformance.rs): each breaks one line the way a port could.

const int MAX_LIGHTS = 32;

// What the scene analysis knows when it builds a pipeline
// (src/model_render.rs, `Specialization`), so the JIT never sees a branch
// the scene cannot take. Each default reads the uniform blocks instead: the
// generic pipeline, which every specialized one must match bit for bit
// (tests/specialization.rs). SHADING is constant_id 0, in model.vert/.frag.
layout(constant_id = 1) const int LIGHT_COUNT = -1;   // -1: flags.w, or counts.x
layout(constant_id = 2) const int TRANSFER = -1;      // -1: counts.y
layout(constant_id = 3) const int ORTHOGRAPHIC = -1;  // -1: counts.z
layout(constant_id = 4) const int MODE = -1;          // -1: flags.x
layout(constant_id = 5) const int SPECULAR = 1;       // 0: k_s = 0 for every object drawn
layout(constant_id = 6) const int TEXTURED = 1;       // 0: untextured, texel = 1 exactly
layout(constant_id = 7) const int KINDS_KNOWN = 0;    // 1: the three masks hold
// Bit n describes the n-th light the object is lit by (its lightList entry).
layout(constant_id = 8) const int POSITIONAL = 0;     // a point or spot light
layout(constant_id = 9) const int SPOT = 0;           // a spot light
layout(constant_id = 10) const int ATTENUATED = 0;    // its attenuation varies with distance
layout(constant_id = 11) const int LIST_IS_PREFIX = 0; // 1: lightList[n] = n, so no lookup is needed
layout(constant_id = 12) const int INFINITE_VIEWER = -1; // -1: counts.w

struct Light {
    vec4 position;       // view space; w = 0: directional, shining from xyz
    vec4 ambient;        // I_a
    vec4 diffuse;        // I_d
    vec4 specular;       // I_s
    vec4 attenuation;    // constant, linear, quadratic, power
    vec4 spotDirection;  // unit view-space direction; w = cos(cutoff)
    vec4 spotParams;     // x = exponent, y = 1 for a spot light
    vec4 halfDir;        // infinite viewer, directional light: normalize(L + (0,0,1)), from the CPU
};

layout(std140, set = 0, binding = 0) uniform Object {
    mat4 projection, modelview, normalMat;
    vec4 ambientColor;   // k_a
    vec4 diffuseColor;   // k_d
    vec4 specColor;      // k_s; w = shininess
    vec4 emissionColor;  // k_e
    ivec4 flags;         // x = mode (1 Blinn-Phong, 2 Phong), y = two-sided, z = draw index,
                         // w = entries of lightList that light this object, or -1: every light
    ivec4 lightList[MAX_LIGHTS / 4];  // the lights that can move this object's codes, 4 per ivec4
};

// Set 1: the material's diffuse texture (a 1x1 white one when it has none,
// so k_d * texel is k_d exactly). Linear values: the sRGB file was decoded
// on the CPU.
layout(set = 1, binding = 0) uniform sampler2D diffuseTexture;

layout(std140, set = 0, binding = 1) uniform Frame {
    ivec4 counts;        // x = light count, y = transfer (0 none, 1 gamma, 2 sRGB), z = orthographic,
                         // w = infinite viewer
    vec4 screen;         // x = screenGamma
    Light lights[MAX_LIGHTS];
};

// The light at view-space point vertPos with unit normal `normal`, in two
// parts, so a texture can modulate k_d per pixel even where the lighting was
// evaluated per vertex:
//   colorLinear = light.other + (k_d * texel) * light.diffuse
// `diffuse` is the sum of att * spot * I_d * max(N.L, 0); `other` holds the
// emission, the ambient terms and the specular terms.
#ifdef DIAG
// Light 0's intermediates, written to float targets by the DIAG variant of
// model.frag so a failing pixel can be traced to the first operation that
// left its interval (src/conformance.rs).
vec3 diagViewDir, diagLightDir, diagHalfDir;
float diagLambertian, diagSpecAngle, diagSpecular, diagAttenuation;
#define DIAG_RECORD(name, value) if (j == 0) { name = value; }
#else
#define DIAG_RECORD(name, value)
#endif

struct Lit {
    vec3 other;
    vec3 diffuse;
};

Lit shade(vec3 vertPos, vec3 normal) {
    // An orthographic camera looks along -Z from everywhere.
    bool orthographic = ORTHOGRAPHIC >= 0 ? ORTHOGRAPHIC != 0 : counts.z != 0;
    // An infinite viewer (opt-in, OpenGL's LOCAL_VIEWER = false) sees along
    // +Z from everywhere, like an orthographic camera.
    bool infiniteViewer = INFINITE_VIEWER >= 0 ? INFINITE_VIEWER != 0 : counts.w != 0;
    vec3 viewDir = orthographic || infiniteViewer ? vec3(0.0, 0.0, 1.0) : normalize(-vertPos);
    float shininess = specColor.w;
    Lit light = Lit(emissionColor.rgb, vec3(0.0));
#ifdef DIAG
    diagViewDir = viewDir;
    diagLightDir = diagHalfDir = vec3(0.0);
    diagLambertian = diagSpecAngle = diagSpecular = diagAttenuation = 0.0;
#endif
    // Only the lights that can move one of this object's codes (lightList);
    // with LIGHT_COUNT constant, the loop over them unrolls.
    bool listed = flags.w >= 0;
    int lightCount = LIGHT_COUNT >= 0 ? LIGHT_COUNT : (listed ? flags.w : counts.x);
    int mode = MODE >= 0 ? MODE : flags.x;
    for (int n = 0; n < lightCount; ++n) {
        int j = listed && LIST_IS_PREFIX == 0 ? lightList[n >> 2][n & 3] : n;
        bool positional = KINDS_KNOWN != 0 ? ((POSITIONAL >> n) & 1) != 0 : lights[j].position.w != 0.0;
        bool spot = KINDS_KNOWN != 0 ? ((SPOT >> n) & 1) != 0 : lights[j].spotParams.y != 0.0;
        // Without distance terms (k = (1, 0, 0, power)) the divisor is
        // k.x + 0·d + 0·d² = k.x exactly, so length() can be skipped.
        bool attenuated = KINDS_KNOWN != 0 ? ((ATTENUATED >> n) & 1) != 0 : true;
        vec3 lightDir;
        float attenuation;
        if (!positional) {
            lightDir = normalize(lights[j].position.xyz);
            attenuation = lights[j].attenuation.w;
        } else if (!attenuated) {
            lightDir = normalize(lights[j].position.xyz - vertPos);
            attenuation = lights[j].attenuation.w / lights[j].attenuation.x;
        } else {
            lightDir = lights[j].position.xyz - vertPos;
            float distance = length(lightDir);
            lightDir = normalize(lightDir);
            vec4 k = lights[j].attenuation;
#ifdef MUTANT_ATTENUATION_DISTANCE
            attenuation = k.w / (k.x + k.y * distance + k.z * distance);
#else
            attenuation = k.w / (k.x + k.y * distance + k.z * distance * distance);
#endif
        }
        if (spot) {
            float spotCos = dot(-lightDir, lights[j].spotDirection.xyz);
            float exponent = lights[j].spotParams.x;
            // exponent 0 is a flat cone: skip pow, whose pow(0, 0) is undefined.
            float spot = exponent == 0.0 ? 1.0 : pow(max(spotCos, 0.0), exponent);
            attenuation *= spotCos >= lights[j].spotDirection.w ? spot : 0.0;
        }

#ifdef MUTANT_NO_CLAMP
        float lambertian = dot(lightDir, normal);
#else
        float lambertian = max(dot(lightDir, normal), 0.0);
#endif
        DIAG_RECORD(diagLightDir, lightDir)
        DIAG_RECORD(diagAttenuation, attenuation)
        DIAG_RECORD(diagLambertian, lambertian)
        float specular = 0.0;

        // SPECULAR = 0: k_s = 0, so the term below is 0 · … = 0 exactly.
        if (SPECULAR != 0 && lambertian > 0.0) {
            // this is blinn phong
            // With an infinite viewer a directional light's H is one
            // constant, computed once on the CPU.
            vec3 halfDir = infiniteViewer && !positional ? lights[j].halfDir.xyz
                                                         : normalize(lightDir + viewDir);
            float specAngle = max(dot(halfDir, normal), 0.0);
            specular = pow(specAngle, shininess);
            DIAG_RECORD(diagHalfDir, halfDir)
            DIAG_RECORD(diagSpecAngle, specAngle)

            // this is phong (for comparison)
            if (mode == 2) {
#ifdef MUTANT_REFLECT_SIGN
                vec3 reflectDir = reflect(lightDir, normal);
#else
                vec3 reflectDir = reflect(-lightDir, normal);
#endif
                specAngle = max(dot(reflectDir, viewDir), 0.0);
                // note that the exponent is different here
#ifdef MUTANT_EXPONENT
                specular = pow(specAngle, shininess);
#else
                specular = pow(specAngle, shininess/4.0);
#endif
                DIAG_RECORD(diagSpecAngle, specAngle)
            }
        }
        DIAG_RECORD(diagSpecular, specular)
        if (SPECULAR != 0) {
            light.other += ambientColor.rgb * lights[j].ambient.rgb +
                specColor.rgb * specular * lights[j].specular.rgb * attenuation;
        } else {
            light.other += ambientColor.rgb * lights[j].ambient.rgb;
        }
        light.diffuse += lambertian * lights[j].diffuse.rgb * attenuation;
    }
    return light;
}

// The output transfer: the lecture's gamma, or the exact sRGB curve, or none
// (float output, or an _SRGB target that encodes on store).
vec3 encode(vec3 colorLinear) {
    int transfer = TRANSFER >= 0 ? TRANSFER : counts.y;
    if (transfer == 1) {
#ifdef MUTANT_GAMMA_TWICE
        return pow(pow(colorLinear, vec3(1.0/screen.x)), vec3(1.0/screen.x));
#else
        return pow(colorLinear, vec3(1.0/screen.x));
#endif
    }
    if (transfer == 2) {
        vec3 low = 12.92 * colorLinear;
        vec3 high = 1.055 * pow(colorLinear, vec3(1.0/2.4)) - 0.055;
        // mix() with a bool vector selects exactly (OpSelect), no blending.
        return mix(low, high, greaterThanEqual(colorLinear, vec3(0.0031308)));
    }
    return colorLinear;
}
