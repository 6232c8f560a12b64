#pragma once
// The methods that `utto run` evaluates. A method is a name and a function that turns one scene
// into a prediction PLY (per-vertex `label` holding ids of the scene's label set, on any vertex
// set: the runner transfers it to the reference mesh). Methods never see the ground truth.

#include <functional>
#include <string>
#include <vector>

#include "utto/eval/label_set.hpp"

namespace utto::pipelines {

/// What a method gets for one scene of a split.
struct SceneInput {
    std::string dataset;   ///< synthrooms | scannet | matterport
    std::string scene_id;  ///< e.g. scene0011_00, 2t7WUuJeko7_region3, room_0007
    std::string geometry;  ///< geometry-only copy of the reference mesh (positions, normals, faces)
    std::string
        depth;  ///< the scene's depth data (.sens file or a SynthRooms folder); may be empty
    eval::LabelSet label_set;  ///< the classes to predict (ids, names)
    std::string work_dir;      ///< per-scene folder shared by all methods and label sets (caches)
    int threads = 0;           ///< the run's thread budget (0 = all cores)
};

/// A method: writes its outputs under `out_dir` (a staged folder) and returns the path of the
/// prediction PLY. Throws utto::Error on failure; the scene is then reported and retried by
/// --resume.
using MethodFunction =
    std::function<std::string(const SceneInput& scene, const std::string& out_dir)>;

struct Method {
    std::string name;
    std::string description;
    MethodFunction run;
};

/// The methods a run can name. Filled explicitly (BuiltinMethods, or a test's own registry).
class MethodRegistry {
  public:
    /// Adds a method; throws Error when the name is empty, has '/' or spaces, or is taken.
    void Register(Method method);
    /// The method called `name`; throws ConfigError listing the registered names otherwise.
    [[nodiscard]] const Method& Find(const std::string& name) const;
    /// Registered names in registration order.
    [[nodiscard]] std::vector<std::string> Names() const;

  private:
    std::vector<Method> methods_;
};

/// The frozen models the `segment` and `backbone` methods use (MakeBackbone etc. specs).
struct SegmentModelSpecs {
    std::string backbone = "builtin";
    std::string text_encoder = "builtin";
    std::string image_encoder = "builtin";
    /// The `fuse2d` methods' 2D inputs: DIR/SCENE_ID/{n}.png label maps (class indices of the
    /// run's label set) or DIR/SCENE_ID/{n}.npy feature maps in `text_encoder`'s space.
    std::string fuse2d_inputs;
};

/// The product's methods (registered by the pipeline stages: refine, segment, reconstruct):
/// `segment` (UTTO with defaults) and `backbone` (the --no-utto baseline) on the geometry mesh.
MethodRegistry BuiltinMethods(const SegmentModelSpecs& models = {});

}  // namespace utto::pipelines
