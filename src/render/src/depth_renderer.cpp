#include "utto/render/depth_renderer.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <string>

#include "utto/core/error.hpp"

namespace utto::render {

struct DepthRenderer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<int32_t> face_label, face_instance;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

namespace {

std::vector<int32_t> FaceScalar(const core::Scene& mesh, const char* name) {
    std::vector<int32_t> out(static_cast<size_t>(mesh.faces.rows()), 0);
    const auto it = mesh.face_scalars.find(name);
    if (it == mesh.face_scalars.end() || it->second.size() != out.size()) return out;
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<int32_t>(std::lround(it->second[i]));
    return out;
}

void InitRay(RTCRayHit& rh, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tfar) {
    rh.ray.org_x = o.x();
    rh.ray.org_y = o.y();
    rh.ray.org_z = o.z();
    rh.ray.dir_x = d.x();
    rh.ray.dir_y = d.y();
    rh.ray.dir_z = d.z();
    rh.ray.tnear = 0.0F;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.0F;
    rh.ray.mask = 0xFFFFFFFFU;  // Debian's Embree is built with ray masks (DEPENDENCIES.md)
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

DepthRenderer::DepthRenderer(const core::Scene& mesh) : impl_(std::make_unique<Impl>()) {
    if (mesh.faces.rows() == 0 || mesh.positions.rows() == 0)
        throw core::Error("synth: depth renderer: the mesh has no triangles");
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) throw core::Error("synth: depth renderer: Embree device creation failed");
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(impl_->scene,
                     RTC_SCENE_FLAG_ROBUST);  // watertight: no cracks along shared edges
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), static_cast<size_t>(mesh.positions.rows())));
    for (Eigen::Index i = 0; i < mesh.positions.rows(); ++i) {
        for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.positions(i, k);
    }
    auto* f = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), static_cast<size_t>(mesh.faces.rows())));
    for (Eigen::Index i = 0; i < mesh.faces.rows(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const int32_t idx = mesh.faces(i, k);
            if (idx < 0 || idx >= mesh.positions.rows())
                throw core::Error("synth: depth renderer: face " + std::to_string(i) +
                                  " has an invalid vertex index");
            f[3 * i + k] = static_cast<unsigned>(idx);
        }
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(impl_->scene);
    impl_->face_label = FaceScalar(mesh, "label");
    impl_->face_instance = FaceScalar(mesh, "instance");
}

DepthRenderer::~DepthRenderer() = default;

DepthFrame DepthRenderer::Render(const Eigen::Isometry3d& camera_to_world,
                                 const PinholeIntrinsics& k, double max_depth) const {
    k.Validate();
    DepthFrame frame;
    frame.width = k.width;
    frame.height = k.height;
    const auto n = static_cast<size_t>(k.width) * static_cast<size_t>(k.height);
    frame.depth.assign(n, 0.0F);
    frame.cos_incidence.assign(n, 0.0F);
    frame.label.assign(n, 0);
    frame.instance.assign(n, 0);
    const Eigen::Matrix3f R = camera_to_world.linear().cast<float>();
    const Eigen::Vector3f origin = camera_to_world.translation().cast<float>();
    const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
    const auto cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy),
               tfar = static_cast<float>(max_depth);
    RTCScene scene = impl_->scene;
    const Impl& impl = *impl_;
    // Coherent packets of 8 rays (4 x 2 pixel tiles), the native AVX2 width of Embree.
    constexpr int kTileW = 4, kTileH = 2;
    const int tiles_y = (k.height + kTileH - 1) / kTileH;
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tiles_y, 2), [&](const tbb::blocked_range<int>& rows) {
            RTCIntersectContext ctx;
            alignas(32) RTCRayHit8 rh;
            alignas(32) int valid[8];
            int pix[8];
            for (int ty = rows.begin(); ty < rows.end(); ++ty) {
                for (int u0 = 0; u0 < k.width; u0 += kTileW) {
                    for (int j = 0; j < 8; ++j) {
                        const int u = u0 + j % kTileW, v = ty * kTileH + j / kTileW;
                        valid[j] = (u < k.width && v < k.height) ? -1 : 0;
                        pix[j] = valid[j] ? v * k.width + u : -1;
                        // Unnormalised direction with camera z = 1, so Embree's t is the z-depth.
                        const Eigen::Vector3f d =
                            R * Eigen::Vector3f((static_cast<float>(u) - cx) * inv_fx,
                                                (static_cast<float>(v) - cy) * inv_fy, 1.0F);
                        rh.ray.org_x[j] = origin.x();
                        rh.ray.org_y[j] = origin.y();
                        rh.ray.org_z[j] = origin.z();
                        rh.ray.dir_x[j] = d.x();
                        rh.ray.dir_y[j] = d.y();
                        rh.ray.dir_z[j] = d.z();
                        rh.ray.tnear[j] = 0.0F;
                        rh.ray.tfar[j] = tfar;
                        rh.ray.time[j] = 0.0F;
                        rh.ray.mask[j] = 0xFFFFFFFFU;  // Debian's Embree is built with ray masks
                        rh.ray.id[j] = static_cast<unsigned>(j);
                        rh.ray.flags[j] = 0;
                        rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
                        rh.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
                        rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
                    }
                    rtcInitIntersectContext(&ctx);
                    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                    rtcIntersect8(valid, scene, &ctx, &rh);
                    for (int j = 0; j < 8; ++j) {
                        if (!valid[j] || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
                        const auto i = static_cast<size_t>(pix[j]);
                        const Eigen::Vector3f ng(rh.hit.Ng_x[j], rh.hit.Ng_y[j], rh.hit.Ng_z[j]);
                        const Eigen::Vector3f d(rh.ray.dir_x[j], rh.ray.dir_y[j], rh.ray.dir_z[j]);
                        frame.depth[i] = rh.ray.tfar[j];
                        frame.cos_incidence[i] =
                            std::abs(ng.dot(d)) / (ng.norm() * d.norm() + 1e-20F);
                        frame.label[i] = impl.face_label[rh.hit.primID[j]];
                        frame.instance[i] = impl.face_instance[rh.hit.primID[j]];
                    }
                }
            }
        });
    return frame;
}

double DepthRenderer::CastRay(const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    InitRay(rh, origin.cast<float>(), direction.normalized().cast<float>(),
            std::numeric_limits<float>::infinity());
    rtcIntersect1(impl_->scene, &ctx, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0 : static_cast<double>(rh.ray.tfar);
}

}  // namespace utto::render
