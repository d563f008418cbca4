// photon_mapper.h - the frame shared by the families that build photon maps and read them at the
// eye's hit points (pm, pm_direct, pm_accurate, fg1, pppm): the build pass (photon_trace and the
// map's structure, once per scene reset, refitted once after the first build), then a sample of
// every pixel as eye_hit_points (the eye's specular tree, hit points at its diffuse hits) followed
// by the family's estimate stages, each in chunks of pixels; the debug views that look at a map
// (photons, density, structure: debug_views.cpp) and the summary's map lines.
// A family says which map(s) it builds and how it reads them through the hooks below.
#pragma once
#include "render/integrator.h"
#include "render/pass.h"
#include "render/photon/photon_map.h"
#include "render/pixel_sampler.h"
#include "render/stage.h"

namespace caustic {

// The first hit point of each pixel as the debug views read it (valid = the pixel had one).
struct HitPointHost {
    float3 p, n;
    bool valid = false;
};

// The -D flags of the k-nearest search's candidate heap beside KNN_MAX_K = max_k: where the
// candidates live on this device (cl/photon/knn.h).
std::vector<std::string> knn_heap_defines(const Device& device, int max_k);

class PhotonMapper : public Integrator {
public:
    explicit PhotonMapper(RenderContext& ctx) : ctx_(ctx) {}
    std::string name() const override { return ctx_.algorithm.name; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return map_built_ && sampler_->done(); }
    void reset(ResetScope scope) override;
    Image image() const override { return sampler_->film().image(); }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return sampler_->film().discarded(); }
    std::vector<std::string> summary() const override;
    // image; with a photon map: photons (every stored photon of debug_photon_map() over the dimmed
    // image), density (share of k found within max_radius at each pixel's first hit point),
    // structure (the grid's cells or the KD-tree's leaves under each pixel, edges drawn, coloured
    // by occupancy or depth)
    std::vector<std::string> debug_views() const override;
    Image debug_view(int index) override;
    void set_debug_pixel(int x, int y) override { debug_x_ = x; debug_y_ = y; }
    // units of eye samples over the maps every device builds alike (pppm: of passes)
    UnitPlan unit_plan() const override { return pixel_unit_plan(ctx_.settings, ctx_.settings.spp); }
    void begin_unit(uint64_t index) override;
    void add_unit(UnitSink& sink) override { sampler_->add_unit(sink); }
    // Whether this reset's maps are built (the build pass ran; the estimate pass comes next).
    bool maps_built() const { return map_built_; }
    PhotonMap& photon_map() { return *map_; }  // the global map (none for fg1)
    // The maps that trace photons (the global map, pm_accurate's caustic map): what a rebuild
    // starts over and bench photons counts.
    virtual std::vector<PhotonMap*> traced_maps() const { return {map_.get()}; }

protected:
    // --- a family's hooks, in the order prepare() and iterate() call them
    // the family's own parameters into typed members, once, before anything compiles (the
    // registry checks each value as it is read: bad input costs no compile)
    virtual void read_params() {}
    // the k-nearest search's candidate heap, compiled (KNN_MAX_K): knn_max_k
    virtual int knn_heap_size() const;
    // the maps, over the program: by default the global map of map_settings()
    virtual void make_maps(Program& prog) { map_ = std::make_unique<PhotonMap>(ctx_, prog, map_settings()); }
    virtual PhotonMapSettings map_settings() const = 0;
    // what eye_hit_points does at a diffuse hit (DIFFUSE_* of cl/photon/hit_point.h)
    virtual uint32_t eye_mode() const = 0;
    // the estimate stage(s) over the maps' current buffers (again after a refit reallocates them):
    // by default the density estimate of the global map at every hit point
    virtual void bind_estimate() { estimate_ = density_estimate(*map_); }
    // after the estimate is bound, before the build steps are listed
    virtual void after_prepare() {}
    virtual void add_build_steps() { map_->add_build_steps(build_); }
    // the sample's stages after eye_hit_points: by default hit_point_estimate (estimate_step)
    virtual void add_sample_steps() { gather_pass_.add("hit_point_estimate", [this] { return estimate_step(); }); }
    // the first build's refit changed buffers (rebind) or will trace again (retrace); called
    // before the estimate is bound again (bind_estimate) and the build restarted (restart_build)
    virtual void after_refit(bool rebind, bool retrace) { (void)rebind; (void)retrace; }
    // a sample of every pixel is in the film and more are to come
    virtual void after_sample() {}
    // a unit begins at sample `first` (the maps stand, unless the family's depend on the sample)
    virtual void on_begin_unit(uint64_t first) { (void)first; }
    // a reset of this scope: rewind the family's own chunked stages; rebuild the maps?
    virtual void on_reset(ResetScope scope) { (void)scope; }
    virtual bool rebuilds_on_reset(ResetScope scope) const { return scope == ResetScope::Scene; }
    virtual void add_progress(Progress& p) const { (void)p; }
    virtual void map_lines(std::vector<std::string>& out) const;
    virtual PhotonMap* debug_photon_map() { return map_.get(); }

    // --- shared pieces the hooks use
    size_t pixels() const { return (size_t)ctx_.settings.width * ctx_.settings.height; }
    // hit_point_estimate over one map at every hit point of a pixel (up to estimate_slots_)
    Stage density_estimate(PhotonMap& map);
    // one chunk of estimate_ over `items` (0: the pixels); once all are launched, `then` (a
    // stage over the pixels, if any) and the end of the sample
    bool estimate_step(size_t items = 0, Stage* then = nullptr);
    // The map's lines of the summary: paths, stored photons, structure, overflow.
    static void describe_map(const char* what, const PhotonMap& map, std::vector<std::string>& out);
    std::vector<HitPointHost> first_hit_points() const;
    // a build that starts over: every traced map emptied, the build pass from its first step
    void restart_build();

    RenderContext& ctx_;
    Program* program_ = nullptr;
    std::unique_ptr<PhotonMap> map_;
    std::unique_ptr<Buffer> no_map_;  // bound where a map is absent (never read there)
    std::unique_ptr<PixelSampler> sampler_;
    Stage eye_, estimate_;
    ChunkedLaunch estimate_chunks_;  // the estimate in chunks of its items (pixels; pm_accurate: pixels x gather chunks)
    int gather_sample_slot_ = -1;    // the estimate's sample argument, when it takes one
    uint32_t slots_ = 4;             // max_hit_points_per_pixel
    uint32_t estimate_slots_ = 1;    // hit points a pixel can have: slots_, 1 without specular surfaces
    std::unique_ptr<Buffer> hit_points_, point_count_, dropped_;
    Pass build_, gather_pass_;
    bool map_built_ = false, capacity_checked_ = false;
    int debug_x_ = -1, debug_y_ = -1;
};

// The scene has specular surfaces (FEATURE_* of the scene): a pixel can have several hit points,
// a caustic map has photons.
bool scene_has_specular(const RenderContext& ctx);

}  // namespace caustic
