// Uniforms shared by every runtime (headless compute/fragment, browser, exports).
// Every shading knob is a uniform, so moving a slider never recompiles. The knobs declared as
// settings in Python (shading, fog, ambient, background), the FEATURE_* bits, the VIEW_* modes
// and MAX_LIGHTS come just before this file, generated from those declarations ("settings").

// camera
uniform vec2 u_resolution;      // full image size in pixels
uniform vec3 u_camPos;
uniform vec3 u_camTarget;
uniform vec3 u_camUp;
uniform float u_fov;            // vertical field of view, degrees

// lights: xyz = position (point) or direction the light travels (directional); w = 1 point, 0 dir
uniform int u_lightCount;
uniform vec4 u_lightPos[MAX_LIGHTS];
uniform vec3 u_lightColor[MAX_LIGHTS];   // colour * intensity
uniform float u_lightK[MAX_LIGHTS];      // soft shadow k per light (else shading.shadow_k)
uniform float u_lightRadius[MAX_LIGHTS]; // lights[i].radius: the Monte Carlo reference's light size

// feature toggles (bitmask of FEATURE_* bits) and view mode (a VIEW_* value)
uniform int u_features;
uniform int u_view;

// A zero the compiler cannot see through: loops that start at ZERO are not unrolled, so
// sceneSDF is inlined once per loop rather than once per iteration (large scenes compile fast).
#define ZERO min(u_maxSteps, 0)

bool featureOn(int bit) { return (u_features & bit) != 0; }
