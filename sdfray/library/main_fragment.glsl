// Fragment entry point (GL < 4.3 fallback, WebGL2): a full-screen triangle per tile.
// u_aaStage 1 is a round of the outlier pass (outliers.glsl): another draw, which reads the
// picture so far (drawn into a float target; alpha 2 where a round shaded it) from u_first.
out vec4 fragColor;
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform ivec2 u_tileSize;
uniform int u_aaStage;          // 0: the picture; 1: a round of the outlier pass
uniform sampler2D u_first;      // stage 1: the picture so far of the tile

void main() {
    // the framebuffer's row 0 is at the bottom; convert to the image's rows from the top
    float rowFromTop = float(u_tileOffset.y) + float(u_tileSize.y) - gl_FragCoord.y;
    vec2 fragCoord = vec2(float(u_tileOffset.x) + gl_FragCoord.x, u_resolution.y - rowFromTop);
    bool outlier = false;
    if (u_aaStage == 1) {
        ivec2 texel = ivec2(gl_FragCoord.xy);
        ivec2 size = u_tileSize;   // u_first can be larger than the tile
        vec3 block[25];
        for (int k = 0; k < 25; k++) {
            ivec2 q = clamp(texel + ivec2(k % 5 - 2, k / 5 - 2), ivec2(0), size - 1);
            block[k] = texelFetch(u_first, q, 0).rgb;
        }
        vec4 own = texelFetch(u_first, texel, 0);
        if (!aaOutlierPass() || own.a > 1.5 || !aaNearOutlier(block, texel, size)) {
            fragColor = own;
            return;
        }
        outlier = true;
    }
    fragColor = vec4(renderAA(fragCoord, outlier), outlier ? 2.0 : 1.0);
}
