// A minimal complete port of phongvk's model (the manual, "Testing your own
// shaders"): the interface exactly as phongvk provides it, the model's rules
// in textbook form, and of phongvk's guards only the three the catalog holds
// every port to (marked RULE). Included by model.vert and model.frag from
// this folder.

layout(std140, set = 0, binding = 0) uniform Object {
    mat4 projection, modelview, normalMat;
    vec4 ambientColor;   // k_a
    vec4 diffuseColor;   // k_d
    vec4 specColor;      // k_s; w = shininess
    vec4 emissionColor;  // k_e
    ivec4 flags;         // x = mode (1 Blinn-Phong, 2 Phong), y = two-sided
    ivec4 lightList[8];  // (not needed: the lights it leaves out cannot move a code)
};

struct Light {
    vec4 position;       // view space; w = 0: directional, shining from xyz
    vec4 ambient, diffuse, specular;
    vec4 attenuation;    // constant, linear, quadratic; w = power
    vec4 spotDirection;  // unit, view space; w = cos(cutoff)
    vec4 spotParams;     // x = exponent, y = 1 for a light with a cone
    vec4 halfDir;        // (not needed)
};

layout(std140, set = 0, binding = 1) uniform Frame {
    ivec4 counts;        // x = lights, y = transfer (0 none, 1 gamma, 2 sRGB), z = orthographic, w = infinite viewer
    vec4 screen;         // x = gamma
    Light lights[32];
};

// The light at view-space point p with unit normal n, in two parts: what the
// texture modulates (the diffuse light, times k_d per pixel) and the rest.
struct Lit { vec3 other; vec3 diffuse; };

// RULE (guard-normalize-tiny-direction): a direction as short as 1e-19 is
// still a direction. normalize() squares it, which underflows f32 below
// about 1e-19, so scale it by a power of two first (exact).
vec3 direction(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return normalize(m < 1.0e-18 ? v * 1.8446744e19 : v);
}

Lit shade(vec3 p, vec3 n) {
    vec3 v = (counts.z != 0 || counts.w != 0) ? vec3(0.0, 0.0, 1.0) : normalize(-p);
    Lit lit = Lit(emissionColor.rgb, vec3(0.0));
    for (int j = 0; j < counts.x; ++j) {
        Light light = lights[j];
        vec3 l;
        float att;
        if (light.position.w == 0.0) {
            l = direction(light.position.xyz);
            att = light.attenuation.w;
        } else {
            l = light.position.xyz - p;
            float d = length(l);
            l = normalize(l);
            // RULE (guard-attenuation-plateau): a point light is a ball of
            // radius 0.01, so the divisor is at least 1e-4.
            att = light.attenuation.w /
                  max(light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d, 1.0e-4);
        }
        if (light.spotParams.y != 0.0) {
            float c = dot(-l, light.spotDirection.xyz);
            att *= c >= light.spotDirection.w ? pow(max(c, 0.0), light.spotParams.x) : 0.0;
        }
        float lambertian = max(dot(l, n), 0.0);
        float specular = 0.0;
        if (lambertian > 0.0) {
            if (flags.x == 2) {
                specular = pow(max(dot(reflect(-l, n), v), 0.0), specColor.w / 4.0);
            } else {
                specular = pow(max(dot(normalize(l + v), n), 0.0), specColor.w);
            }
            // RULE (guard-terminator-ramp): over the last 2^-16 of N.L the
            // specular term ramps down to 0 instead of jumping there.
            specular *= min(lambertian * 65536.0, 1.0);
        }
        lit.other += ambientColor.rgb * light.ambient.rgb +
                     specColor.rgb * specular * light.specular.rgb * att;
        lit.diffuse += lambertian * light.diffuse.rgb * att;
    }
    return lit;
}

vec3 encode(vec3 c) {
    if (counts.y == 1) {
        return pow(c, vec3(1.0 / screen.x));
    }
    if (counts.y == 2) {
        return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThanEqual(c, vec3(0.0031308)));
    }
    return c;
}
