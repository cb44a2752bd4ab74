// Uniforms shared by every runtime (headless compute/fragment, browser, exports).
// Contract: every shading knob is a uniform, so moving a slider never recompiles.
#define MAX_LIGHTS 4

// camera
uniform vec2 u_resolution;      // full image size in pixels
uniform vec3 u_camPos;
uniform vec3 u_camTarget;
uniform vec3 u_camUp;
uniform float u_fov;            // vertical field of view, degrees

// march
uniform int u_maxSteps;         // sphere-tracing iteration cap
uniform float u_maxDist;        // rays stop (miss) beyond this distance
uniform float u_hitEps;         // |d| below this is a hit

// lights: xyz = position (point) or direction the light travels (directional); w = 1 point, 0 dir
uniform int u_lightCount;
uniform vec4 u_lightPos[MAX_LIGHTS];
uniform vec3 u_lightColor[MAX_LIGHTS];   // colour * intensity
uniform float u_lightK[MAX_LIGHTS];      // soft shadow k per light
uniform vec3 u_ambient;                  // ambient colour * strength (scaled by AO)

// the chapter's constants (defaults from the chapter's code)
uniform float u_normalEps;      // 0.001
uniform int u_shadowSteps;      // 64
uniform float u_shadowMint;     // start of the shadow ray
uniform float u_shadowMaxDist;  // maxt for directional lights
uniform float u_shadowMinStep;  // 0.02
uniform float u_shadowMaxStep;  // 0.1
uniform float u_shadowHitEps;   // 0.001
uniform int u_aoSamples;        // 5
uniform float u_aoStart;        // 0.01
uniform float u_aoStep;         // 0.12
uniform float u_aoDecay;        // 0.95
uniform float u_aoStrength;     // 3.0

// atmosphere and output
uniform float u_fogDensity;
uniform vec3 u_fogColor;
uniform vec3 u_background;
uniform float u_gamma;          // 2.2; 1.0 = linear output

// feature toggles (bitmask, FEATURE_* below) and view mode (VIEW_* in views.glsl)
uniform int u_features;
uniform int u_view;
uniform float u_depthMax;       // distance shown as white in the depth view

#define FEATURE_DIFFUSE 1
#define FEATURE_SPECULAR 2
#define FEATURE_SHADOWS 4
#define FEATURE_HARD_SHADOWS 8
#define FEATURE_AO 16
#define FEATURE_FOG 32

// A zero the compiler cannot see through: loops that start at ZERO are not unrolled, so
// sceneSDF is inlined once per loop rather than once per iteration (large scenes compile fast).
#define ZERO min(u_maxSteps, 0)

bool featureOn(int bit) { return (u_features & bit) != 0; }
