// Fragment entry point (GL < 4.3 fallback, WebGL2): a full-screen triangle per tile.
out vec4 fragColor;
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform ivec2 u_tileSize;

void main() {
    // the framebuffer's row 0 is at the bottom; convert to the image's rows from the top
    float rowFromTop = float(u_tileOffset.y) + float(u_tileSize.y) - gl_FragCoord.y;
    vec2 fragCoord = vec2(float(u_tileOffset.x) + gl_FragCoord.x, u_resolution.y - rowFromTop);
    fragColor = vec4(renderAA(fragCoord), 1.0);
}
