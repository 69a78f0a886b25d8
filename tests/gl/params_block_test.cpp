// The technique parameter block as the driver lays it out: every member's offset in
// TechniqueParamsBlock (std140, shaders/common/params_block.glsl) is offsetof of the C++ struct the
// renderer uploads as it is (core/technique_params.h), the block's size is the struct's and its
// binding is kTechniqueParamsBinding, in the mesh program of every technique.
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/generators.h"
#include "gl_fixture.h"

namespace plab::test {
namespace {

struct Member {
    const char* name;  // as GL names it: the block has no instance name, its member is uParams
    size_t offset;
};

#define PLAB_MEMBER(field) Member{"uParams." #field, offsetof(TechniqueParams, field)}
const Member kMembers[] = {
    PLAB_MEMBER(heightScale), PLAB_MEMBER(referencePlane), PLAB_MEMBER(minSteps),      PLAB_MEMBER(maxSteps),
    PLAB_MEMBER(refineSteps), PLAB_MEMBER(coneSteps),      PLAB_MEMBER(distanceSteps), PLAB_MEMBER(maxmipSteps),
    PLAB_MEMBER(mapWidth),    PLAB_MEMBER(mapHeight),      PLAB_MEMBER(wrapRepeat),    PLAB_MEMBER(pyramidLevels),
    PLAB_MEMBER(distanceVoxel), PLAB_MEMBER(distanceScale), PLAB_MEMBER(pyramidMax),  PLAB_MEMBER(stepCap),
    PLAB_MEMBER(layersPerPx),     PLAB_MEMBER(maxmipLodPx),    PLAB_MEMBER(filterReads),   PLAB_MEMBER(heightLevels),
    PLAB_MEMBER(reserved1),   PLAB_MEMBER(reserved2)};
#undef PLAB_MEMBER

TEST(ParamsBlock, DriverOffsetsAreTheCppStructs) {
    Renderer& r = glRenderer();
    for (int k = 0; k < kTechniqueCount; ++k) {
        SCOPED_TRACE(techniqueName(TechniqueKind(k)));
        Preset p = makePreset(TechniqueKind(k), "noise", MeshKind::Plane, 40.0f);
        p.effects = {"lighting"};  // flat reads the block through lighting's height scale
        const HeightMap map = generateHeightMap(p.heightMap.generator);
        r.setScene(p, map, deriveAlbedo(map));
        const GLuint program = r.programId();
        ASSERT_NE(program, 0u);
        const GLuint block = glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, "TechniqueParamsBlock");
        ASSERT_NE(block, GL_INVALID_INDEX) << "the block is not active";
        const GLenum blockProps[] = {GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE, GL_NUM_ACTIVE_VARIABLES};
        GLint blockValues[3] = {};
        glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, block, 3, blockProps, 3, nullptr, blockValues);
        EXPECT_EQ(blockValues[0], kTechniqueParamsBinding);
        EXPECT_EQ(blockValues[1], GLint(sizeof(TechniqueParams)));
        // std140: every member is active, so a member GL has and this list has not is caught.
        EXPECT_EQ(blockValues[2], GLint(std::size(kMembers)));
        for (const Member& m : kMembers) {
            const GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM, m.name);
            ASSERT_NE(index, GL_INVALID_INDEX) << m.name;
            const GLenum props[] = {GL_OFFSET, GL_BLOCK_INDEX};
            GLint values[2] = {};
            glGetProgramResourceiv(program, GL_UNIFORM, index, 2, props, 2, nullptr, values);
            EXPECT_EQ(values[0], GLint(m.offset)) << m.name;
            EXPECT_EQ(values[1], GLint(block)) << m.name;
        }
        EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    }
}

// The uploaded block is what the twin runs with: core's techniqueParams for the scene's settings,
// map, wrap and structures. Read back from the buffer bound at kTechniqueParamsBinding after a frame.
TEST(ParamsBlock, UploadedBlockIsTheTwinsParameters) {
    Renderer& r = glRenderer();
    for (TechniqueKind kind : {TechniqueKind::Pom, TechniqueKind::Distance, TechniqueKind::Maxmip}) {
        SCOPED_TRACE(techniqueName(kind));
        Preset p = makePreset(kind, "noise", MeshKind::Plane, 40.0f);
        p.wrap = Wrap::Clamp;
        p.technique.coneSteps = 17;
        const HeightMap map = generateHeightMap(p.heightMap.generator);
        r.setScene(p, map, deriveAlbedo(map));
        r.render(true);
        GLint buffer = 0;
        glGetIntegeri_v(GL_UNIFORM_BUFFER_BINDING, GLuint(kTechniqueParamsBinding), &buffer);
        ASSERT_NE(buffer, 0);
        TechniqueParams gpu{};
        glGetNamedBufferSubData(GLuint(buffer), 0, sizeof gpu, &gpu);
        const TechniqueParams cpu = techniqueParams(p.technique, map, p.wrap, techniqueResources(p.technique, map, p.wrap));
        EXPECT_EQ(gpu.heightScale, cpu.heightScale);
        EXPECT_EQ(gpu.referencePlane, cpu.referencePlane);
        EXPECT_EQ(gpu.minSteps, cpu.minSteps);
        EXPECT_EQ(gpu.maxSteps, cpu.maxSteps);
        EXPECT_EQ(gpu.refineSteps, cpu.refineSteps);
        EXPECT_EQ(gpu.coneSteps, 17);
        EXPECT_EQ(gpu.distanceSteps, cpu.distanceSteps);
        EXPECT_EQ(gpu.maxmipSteps, cpu.maxmipSteps);
        EXPECT_EQ(gpu.mapWidth, 64);
        EXPECT_EQ(gpu.mapHeight, 64);
        EXPECT_EQ(gpu.wrapRepeat, 0);
        EXPECT_EQ(gpu.pyramidLevels, cpu.pyramidLevels);
        EXPECT_EQ(gpu.distanceVoxel, cpu.distanceVoxel);
        EXPECT_EQ(gpu.distanceScale, cpu.distanceScale);
        EXPECT_EQ(gpu.pyramidMax, cpu.pyramidMax);
        EXPECT_EQ(gpu.stepCap, cpu.stepCap);
        EXPECT_EQ(gpu.stepCap, stepCap(p.technique));  // the debug-steps ramp ends at the table's cap
        EXPECT_EQ(gpu.layersPerPx, cpu.layersPerPx);
        EXPECT_EQ(gpu.maxmipLodPx, cpu.maxmipLodPx);
        EXPECT_EQ(gpu.filterReads, cpu.filterReads);
        EXPECT_EQ(gpu.heightLevels, cpu.heightLevels);
        EXPECT_EQ(gpu.reserved1, 0);
        EXPECT_EQ(kind == TechniqueKind::Maxmip, gpu.pyramidLevels > 0);
        EXPECT_EQ(kind == TechniqueKind::Distance, gpu.distanceScale > 0.0f);
    }
}

}  // namespace
}  // namespace plab::test
