// The techniques' parameters, declared once for GLSL and C++ alike: GLSL holds one in the std140
// uniform block of common/params_block.glsl; C++ compiles this very file over GLM
// (app/core/technique_params.h), fills it with plab::techniqueParams and uploads it as it is.
// Member order makes the std140 layout and the C++ layout the same without padding: twelve 4-byte
// scalars (offsets 0..44), the vec3 at 48 (std140 aligns a vec3 to 16 bytes), the float after it
// in the vec3's fourth slot (60), eight more scalars (64..92; the last two reserved); 96 bytes
// (std140 rounds a block up to 16 bytes, and the C++ struct must be as long). technique_params.h static_asserts the C++ offsets and
// tests/gl/params_block_test.cpp compares them with the driver's. Common subset of GLSL and C++:
// no #define here, so none reaches the C++ header.
struct TechniqueParams {
    float heightScale;     // s >= 0, uv units
    float referencePlane;  // r in [0, 1]: the height that lies on the polygon
    int minSteps;          // POM: layer count seen head-on
    int maxSteps;          // steep/relief/secant: linear steps; POM: layers at grazing angles
    int refineSteps;       // relief, cone: binary steps; secant: secant steps; distance: patch tests beyond distanceSteps
    int coneSteps;         // cone: relaxed cone steps
    int distanceSteps;     // distance: fetches of the trace
    int maxmipSteps;       // maxmip: node visits + patch tests
    // Set from the structures the includer holds (0 where the technique needs none):
    int mapWidth;          // height map texels W, H
    int mapHeight;
    int wrapRepeat;        // 1: repeat, 0: clamp to edge
    int pyramidLevels;     // max pyramid level count (maxmip)
    vec3 distanceVoxel;    // voxel size (u, v, height level) of the distance volume (distance)
    float distanceScale;   // the height scale the distance volume was built for (distance)
    float pyramidMax;      // the max pyramid's root, the map's highest patch corner (maxmip; else 1)
    int stepCap;           // the table's step cap for these settings (core stepCap()): the debug-steps
                           // view's ramp ends there, as the editor's steps heat map does
    // Footprint limits (0 = off; docs/design.md "Steps spent where a pixel can show them"), both
    // read through the pixel's footprint, the technique's `footprint` input:
    int layersPerPx;       // steep/pom/relief/secant: layers per screen pixel the ray crosses
    int maxmipLodPx;       // maxmip: stop at a node whose screen extent is at most this many px
    int filterReads;       // steep/pom/relief/secant: 1 = height reads at the footprint's LOD
    int heightLevels;      // the height map's mip levels, level 0 included (filterReads; else 1)
    int reserved1;         // 0: pad the block to a multiple of 16 bytes
    int reserved2;
};
