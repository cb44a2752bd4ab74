// The outlier pass (aa_outliers on, aa > 1, the beauty view): a second look at the finished
// picture. A pixel that differs from all 8 of its neighbours by more than u_aaOutlier (in its
// most different channel, in output units) took too few samples for the detail in it (a gap
// between leaves, a sphere smaller than a pixel, a highlight a sample caught): it and its 8
// neighbours are shaded again with u_aaOutlierSide x u_aaOutlierSide samples. The entry point
// hands over the first picture's 5 x 5 pixels around this one (block, row by row; 12 is this
// pixel) and where this pixel is in the tile: a pixel on the tile's border is never an outlier.
bool aaIsolated(vec3 block[25], int i) {
    for (int k = 0; k < 9; k++) {
        if (k == 4) continue;
        vec3 d = abs(block[i] - block[i + (k / 3 - 1) * 5 + k % 3 - 1]);
        if (max(d.r, max(d.g, d.b)) <= u_aaOutlier) return false;
    }
    return true;
}
bool aaNearOutlier(vec3 block[25], ivec2 pixel, ivec2 size) {
    for (int k = 0; k < 9; k++) {
        ivec2 q = pixel + ivec2(k % 3 - 1, k / 3 - 1);
        bool inner = q.x >= 1 && q.y >= 1 && q.x <= size.x - 2 && q.y <= size.y - 2;
        if (inner && aaIsolated(block, 6 + (k / 3) * 5 + k % 3)) return true;
    }
    return false;
}

