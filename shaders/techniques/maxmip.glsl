// maxmip: hierarchical traversal of the max-height pyramid (Tevs, Ihrke & Seidel, "Maximum
// mipmaps for fast, accurate, and scalable dynamic height field rendering", I3D 2008; quadtree
// displacement mapping, Drobot, GPU Pro 2009), with the exact bilinear-patch test at level 0, so
// the answer is the exact hit B (docs/design.md) up to float rounding wherever the cap is not reached.
// Includer supplies: vec2 maxMinAt(int level, int index) (a node's max and min, core/max_pyramid.h, every level in
// one flat array; the walk computes the index) and
// vec4 patchCornersAt(ivec2 cell, bool repeat) (the cell's four corner heights, GL gather order).
// Everything is computed in texel space x = u*W - 1/2 relative to the tile To lies in (repeat) or
// absolute (clamp), from the ray's t (descent below the slab top) and the integer patch indices the
// walk keeps: positions are never accumulated, and each advance moves the patch index by at least
// one, so the walk always makes progress. One step = one fetch (one pyramid node, or the four
// corners of one patch in one gather); at most min(maxmipSteps, PLAB_MAXMIP_CAP). The root (the
// map's max) is a parameter, TechniqueParams::pyramidMax, not a fetch. A node whose max equals
// its min is flat (every patch in it is the plane at that height): where the ray leaves it below
// that height, the hit is where the ray comes down to it, with no descent and no patch test (on
// the four perspective bench scenes: 6.9 fetches a pixel before, 5.2 after, the same answers).
// With TechniqueParams::maxmipLodPx > 0 (the footprint limit, off by default) the descent stops at
// the coarsest level whose nodes are at most that many screen pixels wide (through the pixel's
// footprint) and answers where the ray meets that node's top, wherever the ray comes down to the
// node's min before it leaves the node: B then lies between the two, in the node, so the answer is
// short of B by less than the node's screen extent. Where the ray leaves first (it may pass over a
// groove the node holds), the walk goes on as without the limit. Drobot's quadtree displacement
// mapping (GPU Pro, 2009) stops at a LOD for the same reason.

// A cap on the levels below the walk's start (the loop that finds where that level begins): the
// start is at most the pyramid's top, under 16 levels (maps are at most 4096 texels a side, so 13).
// The cap is 64, not 16, so that the compiler does not unroll that loop (techniques/common.glsl,
// PLAB_REFINE_LOOP_CAP): it runs `level` bodies.
#define PLAB_MAXMIP_MAX_LEVELS 64



// The cell after a move of d patches to relative index pIdx, from the cell c before it; |d| <= 2n.
int plabMaxmipCellStep(int c, int pIdx, int d, int n, bool repeat) {
    if (!repeat) return clamp(pIdx, -1, n - 1) + 1;
    int k = c + d;
    k += k < 0 ? n : 0;
    k += k < 0 ? n : 0;
    k -= k >= n ? n : 0;
    k -= k >= n ? n : 0;
    return k;
}

// The boundary the ray crosses when it leaves, along one axis, the level-`level` node holding
// relative patch pIdx (cell c), moving with sign(g): the relative index of the first patch past the
// node (g > 0) or of the node's first patch (g < 0). `open`: no boundary on that side (g == 0, or
// clamp's outer strip).
int plabMaxmipEdge(int pIdx, int c, int level, int n, bool repeat, float g, PLAB_OUT(bool) open) {
    int cells = repeat ? n : n + 1;
    int loC = (c >> level) << level;
    int hiC = min(loC + (1 << level), cells);
    open = g == 0.0f || (!repeat && (g > 0.0f ? hiC == cells : loC == 0));
    return (repeat ? pIdx - c : -1) + (g > 0.0f ? hiC : loC);
}


// The walk's one move from the level-`level` node holding cell (cx, cy), whose exit is at tx, ty
// through edges ex, ey (plabMaxmipEdge), to the ray's point at tNew; returns the level to test
// next. `above`: the ray left the node above its max and tNew is that exit: step into the next
// node along the ray (the exiting axis moves past the node's edge, the other follows the ray but
// never backwards) and ascend only when that leaves the parent and the ray is `clear`
// (plabMaxmipClear). Tevs et al. 2008 go up one level after every advance; inside the same parent,
// that parent's exit is still below its max, so testing it again would only send the walk back
// down; and a ray that leaves the node only just above its max mostly finds the next parent's max
// above it too, so the climb would cost a step to come back down. Else tNew is where the ray comes
// down to the node's max, inside the node: descend into the child holding that point. Indices
// never move backwards, so rounding cannot undo progress. Any choice of level gives the same
// answer; these choices only save steps.
int plabMaxmipMove(float x0, float y0, float gx, float gy, float tx, float ty, float tNew, int ex, int ey,
                   bool above, bool clear, int level, int top, int W, int H, bool repeat, PLAB_INOUT(int) cx,
                   PLAB_INOUT(int) cy, PLAB_INOUT(int) px, PLAB_INOUT(int) py) {
    int nx = plabDirFloor(x0 + gx * tNew, gx);
    int ny = plabDirFloor(y0 + gy * tNew, gy);
    if (above && tx <= ty) nx = gx > 0.0f ? ex : ex - 1;
    if (above && ty <= tx) ny = gy > 0.0f ? ey : ey - 1;
    nx = gx > 0.0f ? max(nx, px) : (gx < 0.0f ? min(nx, px) : px);
    ny = gy > 0.0f ? max(ny, py) : (gy < 0.0f ? min(ny, py) : py);
    int ncx = plabMaxmipCellStep(cx, nx, nx - px, W, repeat);
    int ncy = plabMaxmipCellStep(cy, ny, ny - py, H, repeat);
    int up = min(level + 1, top);
    bool sameParent = (ncx >> up) == (cx >> up) && (ncy >> up) == (cy >> up);
    cx = ncx;
    cy = ncy;
    px = nx;
    py = ny;
    return above ? (sameParent || !clear ? level : up) : level - 1;
}

// Whether a ray that leaves a level-`level` node above its max (margin: how far above, in the
// slab's height units, at the exit) is clear enough to climb: it stays above that height across
// one parent's width at least, the parent being 2^(level+1) patches wide and the ray descending
// one unit of t per gMax = max(|gx|, |gy|) patches along its major axis. On the four perspective
// bench scenes this cut the fetches at each 4 x 2 group's slowest pixel from 7.99 to 7.19 a
// pixel (exact maxmip) and maxmip's time from 2.30x flat to 2.19x (llvmpipe, three alternated
// runs); on eight other maps (four of them real texture sets, orthographic views) from 11.77 to
// 10.85; the answers are the same. In a CPU simulation of the walk (sine, bumps, bricks, pillars
// and pits maps of 256, 1024 and 2048 texels, orthographic views from 60 to 5 degrees) it saved
// steps on every map and size (1.5-10% of each group's slowest pixel's). Rules by level alone did
// less: climbing only where the move also leaves the grandparent, 7.57 on the scenes above; from
// level L only where it leaves the level-(2L + 2) node, 7.34, but more steps than before on the
// larger simulated maps (pillars at 2048: 32.8 against 21.5), where it climbs too seldom.
bool plabMaxmipClear(float margin, float gMax, int level) {
    return margin * gMax > float(2 << level);
}

// Level k of the pyramid is ceil(cells / 2^k) = ((cells - 1) >> k) + 1 nodes a side
// (core/max_pyramid.h), so the levels' first texels in the flat buffer follow from one another
// without a table: the walk keeps the current level's first texel `base` as it moves.
int plabMaxmipSide(int cells, int level) { return ((cells - 1) >> level) + 1; }
int plabMaxmipLevelTexels(int cellsX, int cellsY, int level) {
    return plabMaxmipSide(cellsX, level) * plabMaxmipSide(cellsY, level);
}

// The node test both walks make, the node's (max, min) read: `above` where the ray leaves the node
// (exit at tExit) above its max. Where it leaves below, two cases answer at once, where the ray
// comes down to the node's top (or t, already below it): a flat node (max == min: every corner
// height in it is one value, so every bilinear patch in it is the plane at that height) is hit
// exactly there; and under the footprint limit a node no wider than the pixel allows
// (level <= lodLevel), which the ray leaves no higher than its min, holds B. tExit >= s: the node
// holds the slab bottom, never above the relief.
bool plabMaxmipAnswersHere(vec2 node, float tExit, int level, int lodLevel, float s, float r, float z0,
                           PLAB_OUT(bool) above) {
    above = tExit < s && z0 - tExit > s * (node.x - r);
    return !above && (node.x == node.y || (level <= lodLevel && min(s * (1.0f - node.y), s) <= tExit));
}

// The move of plabMaxmipWalkPow2 (plabMaxmipMove without the cells, in the walk's mirrored indices,
// where the ray moves towards +x and +y) to the ray's point at tNew from the level-`level` node
// whose exit is tx, ty through edges ex, ey; returns the level to test next.
int plabMaxmipMovePow2(float x0, float y0, float gx, float gy, float tx, float ty, float tNew, int ex, int ey,
                       bool above, bool clear, int level, int top, int W, int H, PLAB_INOUT(int) px,
                       PLAB_INOUT(int) py) {
    int nx = int(floor(x0 + gx * tNew));
    int ny = int(floor(y0 + gy * tNew));
    if (above && tx <= ty) nx = ex;
    if (above && ty <= tx) ny = ey;
    nx = max(nx, px);  // indices never move backwards (gx == 0: floor(x0) is px already)
    ny = max(ny, py);
    // The parent compared by cells, as plabMaxmipMove does: a level at or above a side's log2
    // holds that side whole, so crossing a tile edge there does not leave the parent. The cells
    // share their parent where they agree above bit `up`. (A mirrored cell is the cell with every
    // bit flipped, the same flip for both: the comparison holds.)
    int up = min(level + 1, top);
    bool sameParent = ((((nx ^ px) & (W - 1)) | ((ny ^ py) & (H - 1))) >> up) == 0;
    px = nx;
    py = ny;
    return above ? (sameParent || !clear ? level : up) : level - 1;
}

// The first texel of level `level` of a 2^lw x 2^lh map's pyramid (core/max_pyramid.h: every level
// row-major, finest first), for level <= m = min(lw, lh), the highest level either walk visits
// (plabMaxmipTrace's `top`). Level k <= m is 2^(lw - k) x 2^(lh - k) = 2^d 4^(m - k) texels (d = |lw - lh|),
// so the levels below k sum to 2^d (Q(m + 1) - Q(m + 1 - k)) with Q(i) = (4^i - 1) / 3, whose bits are
// i pairs 01: 0x55555555 >> (32 - 2i) for 1 <= i <= 16. `shift0` = 30 - 2m and `q0` = Q(m + 1) are the
// walk's constants, so a step pays three operations for its level's start (and carries none).
int plabMaxmipPow2Base(int q0, int shift0, int d, int level) {
    return (q0 - (0x55555555 >> (shift0 + 2 * level))) << d;
}

// True where the walk may take plabMaxmipWalkPow2: a repeat-wrapped map whose sides are both
// powers of two (most texture sets).
bool plabMaxmipPow2(TechniqueParams p) {
    return p.wrapRepeat != 0 && p.mapWidth > 0 && p.mapHeight > 0 && (p.mapWidth & (p.mapWidth - 1)) == 0 &&
           (p.mapHeight & (p.mapHeight - 1)) == 0;
}

// The walk of plabMaxmipTrace for plabMaxmipPow2 maps: the same nodes in the same order, so the
// same answer and counts, with less arithmetic a step. A repeat tile of W = 2^lw cells is whole
// level-k nodes (k <= top <= min(lw, lh)), so a node's patches in the ray's own (unwrapped) patch
// indices are those with the same index >> k, its edges multiples of 2^k, its cell the index &
// (W - 1): no cell indices to carry and wrap, a level's size is (W >> k) x (H >> k) and its first
// texel is closed-form (plabMaxmipPow2Base). (Whether a move leaves the parent is still read from
// the cells: plabMaxmipMovePow2.) Each axis the ray
// descends along towards -x (or -y) is mirrored, x' = -x: patch p, which holds [p, p + 1), becomes
// p' = ~p = -p - 1, which holds [p', p' + 1) again, and its cell is p' & (W - 1) with every bit
// flipped. Negation is exact, so every edge, exit and index is the one the unmirrored walk
// computes, and the walk needs no sign tests: it always moves towards +x and +y. On the four
// perspective bench scenes (llvmpipe, maxmip only, three paired runs), 2.35x flat's time against
// the general walk's 2.67x in the same shaders.
// The shader variant says which walk it holds (PLAB_POW2_REPEAT, core/variant.h); the C++ twin holds
// both and asks plabMaxmipPow2.
vec2 plabMaxmipWalkPow2(vec2 To, vec2 dir, float z0, float s, float r, float x0, float y0, float gx, float gy,
                        float t, int px, int py, int level, int top, int lodLevel, int cap, int W, int H,
                        PLAB_INOUT(int) steps, PLAB_OUT(bool) capReached) {
    capReached = false;
    int lw = plabFloorLog2(float(W));  // the sides' log2 (powers of two; GLSL ES 3.00 has no findMSB)
    int lh = plabFloorLog2(float(H));
    int d = abs(lw - lh);
    int shift0 = 30 - 2 * min(lw, lh);
    int q0 = 0x55555555 >> shift0;
    bool flipX = gx < 0.0f;
    bool flipY = gy < 0.0f;
    int flipCellX = flipX ? W - 1 : 0;  // a mirrored index's cell is (p' & (W - 1)) ^ flipCellX
    int flipCellY = flipY ? H - 1 : 0;
    float mx0 = flipX ? -x0 : x0;
    float my0 = flipY ? -y0 : y0;
    float mgx = abs(gx);
    float mgy = abs(gy);
    // A still axis (g == 0) never exits: its exit (edge - x') / g', with edge - x' > 0, is made at
    // least 3e38 (or +inf) by the factor, so the other axis's always comes first.
    float invGx = mgx > 0.0f ? 1.0f / mgx : 3.0e38f;
    float invGy = mgy > 0.0f ? 1.0f / mgy : 3.0e38f;
    float gMax = max(mgx, mgy);
    int mpx = flipX ? ~px : px;
    int mpy = flipY ? ~py : py;
    for (int pass = 0; pass < PLAB_MAXMIP_CAP; ++pass) {
        if (steps >= cap) break;
        bool candidate = false;
        for (int k = 0; k < PLAB_MAXMIP_CAP; ++k) {
            if (steps >= cap) break;
            plabIterationCount += 1;
            // level <= top <= min(lw, lh): a node is 2^level patches a side
            int ex = ((mpx >> level) + 1) << level;  // the first patch past the node (plabMaxmipEdge)
            int ey = ((mpy >> level) + 1) << level;
            float tx = (float(ex) - mx0) * invGx;
            float ty = (float(ey) - my0) * invGy;
            float tExit = max(min(tx, ty), t);
            steps += 1;
            PLAB_RECORD(To + dir * (z0 - t), z0 - t);
            int cellX = (mpx & (W - 1)) ^ flipCellX;
            int cellY = (mpy & (H - 1)) ^ flipCellY;
            vec2 node = maxMinAt(level, plabMaxmipPow2Base(q0, shift0, d, level) + ((cellY >> level) << (lw - level)) +
                                            (cellX >> level));
            float maxH = node.x;
            bool above;
            if (plabMaxmipAnswersHere(node, tExit, level, lodLevel, s, r, z0, above))
                return To + dir * (z0 - min(max(t, s * (1.0f - maxH)), s));
            if (!above && level == 0) {
                candidate = true;
                break;
            }
            float tNew = above ? tExit : max(t, s * (1.0f - maxH));
            bool clear = plabMaxmipClear((z0 - tExit) - s * (maxH - r), gMax, level);
            level = plabMaxmipMovePow2(mx0, my0, mgx, mgy, tx, ty, tNew, ex, ey, above, clear, level, top, W, H, mpx,
                                       mpy);
            t = tNew;
        }
        if (!candidate || steps >= cap) break;
        plabIterationCount += 1;
        steps += 1;
        PLAB_RECORD(To + dir * (z0 - t), z0 - t);
        // The patch's exit, as the node loop found it at level 0 (recomputed: cheaper here, once a
        // pass, than carried out of every step).
        int ex = mpx + 1;
        int ey = mpy + 1;
        float tx = (float(ex) - mx0) * invGx;
        float ty = (float(ey) - my0) * invGy;
        float tExit = max(min(tx, ty), t);
        float tOut = min(tExit, s);
        int cx = (mpx & (W - 1)) ^ flipCellX;
        int cy = (mpy & (H - 1)) ^ flipCellY;
        vec4 corners = patchCornersAt(ivec2(cx, cy), true);
        float sigma = plabPatchHit(corners, x0, y0, gx, gy, t, tOut, flipX ? ~mpx : mpx, flipY ? ~mpy : mpy, cx, cy,
                                   W, H, true, z0, s, r);
        if (sigma >= 0.0f) return To + dir * (z0 - min(t + sigma * (tOut - t), s));
        // A candidate's ray leaves the patch no higher than its max, so it is never clear: no climb.
        level = plabMaxmipMovePow2(mx0, my0, mgx, mgy, tx, ty, tExit, ex, ey, true, false, 0, top, W, H, mpx, mpy);
        t = tExit;
    }
    capReached = true;
    return To + dir * (z0 - t);
}

// The traversal. capReached is true when the loop ran out (or the ray is too long for float patch
// indices); the uv is then the ray's deepest point known to lie above the relief.
// The footprint limit's level: the largest L with 2^L texels at most maxmipLodPx screen pixels
// along both texel axes (their screen lengths through J^-1), at most `top`; -1 where the limit is
// off, the footprint unknown or a texel already wider than the limit.
// With J = [a b; c e] (plabScreenLength), J^-1 takes a texel along u, (1/W, 0), to (e, -c) / (W det)
// and one along v to (-b, a) / (H det); L = floor(log2(maxmipLodPx / t)) with t the longer, taken
// from the squared lengths as floor(log2(maxmipLodPx^2 det^2 / max(...)) / 2): one division, no
// square root (this runs in every pixel, limit on or off, and llvmpipe pays for every operation).
int plabMaxmipLodLevel(vec4 footprint, int W, int H, int top, TechniqueParams p) {
    if (p.maxmipLodPx <= 0) return -1;
    float a = footprint.x;
    float c = footprint.y;
    float b = footprint.z;
    float e = footprint.w;
    float det = a * e - b * c;
    float frob = a * a + b * b + c * c + e * e;
    if (!(abs(det) > 1e-4f * frob) || !(frob < 1e30f)) return -1;  // as plabScreenLength
    float fw = float(W);
    float fh = float(H);
    float texel2 = max((e * e + c * c) / (fw * fw), (a * a + b * b) / (fh * fh));  // t^2 det^2
    float lod = float(p.maxmipLodPx);
    float ratio2 = lod * lod * det * det / texel2;  // (maxmipLodPx / t)^2
    if (!(ratio2 == ratio2)) return -1;
    if (!(ratio2 < 3.0e38f)) return top;
    int l = plabFloorLog2(ratio2) >> 1;  // floor(log2(ratio2) / 2), exactly (0 and denormals: < 0)
    return l < 0 ? -1 : min(l, top);
}

vec2 plabMaxmipTrace(vec2 To, vec3 E, vec4 pixelFootprint, TechniqueParams p, PLAB_OUT(int) steps,
                     PLAB_OUT(bool) capReached) {
    steps = 0;
    capReached = false;
    if (!plabEyeUsable(E) || !(p.heightScale > 0.0f) || p.pyramidLevels < 1) return To;
    float s = p.heightScale;
    float r = p.referencePlane;
    int W = p.mapWidth;
    int H = p.mapHeight;
    bool repeat = p.wrapRepeat != 0;
    vec2 dir = vec2(E.x, E.y) / E.z;
    float z0 = s * (1.0f - r);
    vec2 tile = repeat ? floor(To) : vec2(0.0f);
    float gx = -dir.x * float(W);  // patches per unit of descent t; descending moves toward -E.xy
    float gy = -dir.y * float(H);
    float xTo = (To.x - tile.x) * float(W) - 0.5f;
    float yTo = (To.y - tile.y) * float(H) - 0.5f;
    float x0 = xTo - z0 * gx;
    float y0 = yTo - z0 * gy;
    if (!(abs(gx) * s < PLAB_MAXMIP_MAX_PATCHES) || !(abs(gy) * s < PLAB_MAXMIP_MAX_PATCHES) ||
        !(abs(x0) < PLAB_MAXMIP_MAX_PATCHES) || !(abs(y0) < PLAB_MAXMIP_MAX_PATCHES)) {
        capReached = true;
        return To;
    }
    // The walk climbs no higher than the level where the shorter side is one node (for a square map,
    // the root): above it every node spans that whole side, and plabMaxmipPow2Base's arithmetic holds
    // up to there. Both walks stop there, so they visit the same nodes.
    int cellsX = repeat ? W : W + 1;  // level-0 cells a side (core/max_pyramid.h)
    int cellsY = repeat ? H : H + 1;
    int top = min(p.pyramidLevels - 1, plabCeilLog2(float(min(cellsX, cellsY))));
    int cap = min(max(p.maxmipSteps, 1), PLAB_MAXMIP_CAP);

    // No relief above the map's max: start where the ray comes down to it.
    float globalMax = p.pyramidMax;  // the pyramid's root, a parameter: no fetch
    float t = max(0.0f, s * (1.0f - globalMax));
    int px = plabDirFloor(x0 + gx * t, gx);
    int py = plabDirFloor(y0 + gy * t, gy);
    // Start low, not at the root: at the level whose nodes are about the square root of the ray's
    // footprint over the rest of the slab wide (half its log2; at 90 degrees the footprint is under
    // one texel and the walk starts at the patch). A descent from higher up mostly finds each
    // ancestor's max above the ray, while the walk climbs cheaply where the relief is low (one
    // level per parent it leaves). Mean iterations over presets/bench (128x128, every elevation):
    // from the root 16.7, from the footprint's level 12.9, from half of it 11.1, from level 0 11.4.
    // Any start level gives the same answer.
    float footprint = max(abs(gx), abs(gy)) * (s - t);
    int level = footprint < 1.0f ? 0 : min(top, plabCeilLog2(footprint) / 2);
    // Under the footprint limit no node finer than lodLevel is visited: start there at the least.
    int lodLevel = plabMaxmipLodLevel(pixelFootprint, W, H, top, p);
    level = max(level, lodLevel);
#if !defined(PLAB_POW2_REPEAT) || PLAB_POW2_REPEAT
    if (plabMaxmipPow2(p))
        return plabMaxmipWalkPow2(To, dir, z0, s, r, x0, y0, gx, gy, t, px, py, level, top, lodLevel, cap, W, H,
                                  steps, capReached);
#endif
#if !defined(PLAB_POW2_REPEAT) || !PLAB_POW2_REPEAT
    float invGx = gx != 0.0f ? 1.0f / gx : 0.0f;
    float invGy = gy != 0.0f ? 1.0f / gy : 0.0f;
    float gMax = max(abs(gx), abs(gy));
    int cx = plabMaxmipCell(px, W, repeat);
    int cy = plabMaxmipCell(py, H, repeat);
    int base = 0;
    for (int k = 0; k < PLAB_MAXMIP_MAX_LEVELS; ++k) {  // no more than `level` (< 16) bodies run
        if (k >= level) break;
        base += plabMaxmipLevelTexels(cellsX, cellsY, k);
    }
    // Two loops, so that the expensive exact patch test runs once per candidate patch rather than
    // beside every node test (a SIMD machine runs both sides of a branch; a loop runs only while
    // some lane is in it, though llvmpipe runs its body once even when none is): the inner loop walks the pyramid, one node max per step (level 0: the patch's max),
    // to the next patch that the ray leaves below its max; the outer one tests that patch exactly.
    // `steps` counts both and stops both at the cap.
    for (int pass = 0; pass < PLAB_MAXMIP_CAP; ++pass) {
        if (steps >= cap) break;
        bool candidate = false;
        int ex = 0, ey = 0;
        float tx = 0.0f, ty = 0.0f, tExit = 0.0f;
        for (int k = 0; k < PLAB_MAXMIP_CAP; ++k) {
            if (steps >= cap) break;
            plabIterationCount += 1;
            bool openX, openY;
            ex = plabMaxmipEdge(px, cx, level, W, repeat, gx, openX);
            ey = plabMaxmipEdge(py, cy, level, H, repeat, gy, openY);
            tx = openX ? 3.0e38f : (float(ex) - x0) * invGx;
            ty = openY ? 3.0e38f : (float(ey) - y0) * invGy;
            tExit = max(min(tx, ty), t);
            steps += 1;
            PLAB_RECORD(To + dir * (z0 - t), z0 - t);
            vec2 node = maxMinAt(level, base + (cy >> level) * plabMaxmipSide(cellsX, level) + (cx >> level));
            float maxH = node.x;
            bool above;
            if (plabMaxmipAnswersHere(node, tExit, level, lodLevel, s, r, z0, above))
                return To + dir * (z0 - min(max(t, s * (1.0f - maxH)), s));
            if (!above && level == 0) {
                candidate = true;
                break;
            }
            // One move for both outcomes (plabMaxmipMove), so that a SIMD machine runs one path
            // whichever way its lanes go. Leaving below the max, nothing in the node reaches above
            // it, so the ray meets nothing here before it comes down to that height: t moves there
            // before the descent (Tevs et al. intersect the node's top plane likewise).
            float tNew = above ? tExit : max(t, s * (1.0f - maxH));
            bool clear = plabMaxmipClear((z0 - tExit) - s * (maxH - r), gMax, level);
            int next = plabMaxmipMove(x0, y0, gx, gy, tx, ty, tNew, ex, ey, above, clear, level, top, W, H, repeat,
                                      cx, cy, px, py);
            base += next > level ? plabMaxmipLevelTexels(cellsX, cellsY, level)
                                 : (next < level ? -plabMaxmipLevelTexels(cellsX, cellsY, next) : 0);
            level = next;
            t = tNew;
        }
        if (!candidate || steps >= cap) break;
        // The exact test of this patch over the t-interval the ray spends in it.
        plabIterationCount += 1;
        steps += 1;
        PLAB_RECORD(To + dir * (z0 - t), z0 - t);
        float tOut = min(tExit, s);
        vec4 corners = patchCornersAt(ivec2(cx, cy), repeat);
        float sigma = plabPatchHit(corners, x0, y0, gx, gy, t, tOut, px, py, cx, cy, W, H, repeat, z0, s, r);
        if (sigma >= 0.0f) return To + dir * (z0 - min(t + sigma * (tOut - t), s));
        level = plabMaxmipMove(x0, y0, gx, gy, tx, ty, tExit, ex, ey, true, false, 0, top, W, H, repeat, cx, cy, px,
                               py);  // never clear after a candidate (the power-of-two walk says why)
        base += level > 0 ? plabMaxmipLevelTexels(cellsX, cellsY, 0) : 0;
        t = tExit;
    }
#endif
    capReached = true;
    return To + dir * (z0 - t);
}
