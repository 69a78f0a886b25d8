// Seeing the math, one part of the editor (app/editor/editor.cpp wires it): the probe of the pixel
// under the cursor (the CPU twins and the cross-section), the error heat maps (their exact hits on
// a worker, a band of targets read back a frame) and the accuracy panel's sweeps (the accuracy
// check and "cheapest that meets it", one GL unit a frame). It knows the editor only through
// AnalysisHost.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <glad/gl.h>
#include <glm/vec2.hpp>

#include "core/heat_map.h"
#include "core/heightmap.h"
#include "core/image.h"
#include "core/mesh.h"
#include "core/preset.h"
#include "ui/editor_state.h"
#include "ui/heat_map_job.h"

namespace plab {
class Renderer;
}
namespace plab::ui {
struct MathView;
struct SolverScene;
}  // namespace plab::ui

namespace plab::editor {

class AccuracySweep;
class CheapestSweep;

class AnalysisHost {
public:
    virtual ~AnalysisHost() = default;
    virtual Renderer& renderer() = 0;
    virtual ui::EditorState& state() = 0;
    virtual ui::MathView& math() = 0;
    virtual const HeightMap& heightMap() const = 0;
    virtual const Image& albedo() const = 0;
    virtual bool logProbe() const = 0;          // --log-probe: the probed pixel's answers logged
    virtual bool reducedOnScreen() const = 0;   // the frame on screen is a reduced one
    virtual bool structuresRunning() const = 0;  // a structure is being built (its twin would build it too)
    virtual uint64_t renderGeneration() const = 0;  // bumped by every render of the scene
    virtual uint64_t documentVersion() const = 0;   // bumped by every change to the view, scene or maps
    virtual void applyChanges(const ui::Changes& changes) = 0;
    virtual void logLine(const std::string& line) = 0;
};

class Analysis {
public:
    explicit Analysis(AnalysisHost& host);
    ~Analysis();
    Analysis(const Analysis&) = delete;
    Analysis& operator=(const Analysis&) = delete;

    // A new scene: the exact-hit solver and the mesh follow the document's map, wrap and mesh.
    void sceneChanged();
    // Once a frame, after the scene is drawn (each reads the frame's targets where it needs to).
    void updatePixelProbe();
    void updateHeatMap();
    void updateSweeps();

    // Work in flight (the heat map's job, a sweep), and whether it has GL work for the next frame.
    bool active() const;
    bool wantsFrame() const;
    bool sweepFrame() const { return mSweepFrame; }  // this frame did a sweep's GL work

private:
    using Clock = std::chrono::steady_clock;
    void startHeatMapJob(glm::ivec2 size);
    void takeHeatMapRows();
    void showHeatImage(HeatMapImage image);
    void startSwimJob();
    void takeSwimResult();
    void startSweep(bool accuracy);
    void finishAccuracy();
    void finishCheapest();

    AnalysisHost& mHost;
    // mHost.heightMap() (a copy) and its solver for the document's wrap, shared with the workers.
    std::shared_ptr<const ui::SolverScene> mExact;
    Mesh mMesh;  // the document's mesh (CPU ray casts)
    std::optional<std::pair<glm::ivec2, uint64_t>> mProbedAt;  // pixel and generation of math.pixel
    uint64_t mHeatGeneration = ~uint64_t(0);
    GLuint mHeatTexture = 0;
    std::unique_ptr<Renderer> mBench;  // the accuracy check's own low-resolution renderer
    // Long work off the UI thread: the error heat map's exact hits on a worker, filled in as bands
    // arrive; the accuracy panel's sweeps one GL unit a frame, their exact hits on a worker. A
    // change to the document (documentVersion) cancels the heat map's job (a new frame starts
    // another) and restarts a sweep on the new view.
    ui::HeatMapJob mHeatJob;
    Clock::time_point mHeatStart;
    int mHeatFrames = 0;       // frames drawn while it filled
    int mHeatReadRows = 32;    // target rows read back a frame (adapts to the readback's speed)
    double mHeatReadMs = 0.0;  // spent reading back for the job in flight
    // The swim heat map (core/swim.h swimField) of one full frame, on a worker: the twin and B at
    // +-0.5 degree at every swimStride-th pixel; a new frame cancels it.
    struct SwimJob;
    std::unique_ptr<SwimJob> mSwimJob;
    std::unique_ptr<AccuracySweep> mAccuracySweep;
    std::unique_ptr<CheapestSweep> mCheapestSweep;
    uint64_t mSweepVersion = 0;  // the version the sweep in flight measures
    Clock::time_point mSweepStart;
    int mSweepFrames = 0;
    bool mSweepFrame = false;
};

}  // namespace plab::editor
