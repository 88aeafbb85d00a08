#include "vs_nav_sim/renderer.h"

#include <algorithm>
#include <stdexcept>

#include <mrpt/img/CImage.h>
#include <mrpt/img/TCamera.h>
#include <mrpt/opengl/CFBORender.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CSetOfTexturedTriangles.h>
#include <mrpt/opengl/CSetOfTriangles.h>
#include <mrpt/poses/CPose3D.h>
#include <opencv2/imgproc.hpp>

namespace vs_nav_sim {
namespace {

mrpt::opengl::TTriangle::Vertex vertex(const Eigen::Vector3d& p, const Eigen::Vector2d& uv, const Color& c) {
  mrpt::opengl::TTriangle::Vertex v;
  v.xyzrgba.pt = mrpt::math::TPoint3Df(float(p.x()), float(p.y()), float(p.z()));
  auto u8 = [](double x) { return static_cast<uint8_t>(std::clamp(x, 0.0, 1.0) * 255.0 + 0.5); };
  v.xyzrgba.r = u8(c.r);
  v.xyzrgba.g = u8(c.g);
  v.xyzrgba.b = u8(c.b);
  v.xyzrgba.a = 255;
  v.uv = mrpt::math::TVector2Df(float(uv.x()), float(uv.y()));
  return v;
}

}  // namespace

struct SceneRenderer::Impl {
  mrpt::opengl::COpenGLScene::Ptr scene;
  std::map<std::pair<int, int>, std::unique_ptr<mrpt::opengl::CFBORender>> renderers;
  mrpt::img::CImage frame;
};

SceneRenderer::SceneRenderer(const SceneGeometry& g, double near_clip, double far_clip) : impl_(std::make_unique<Impl>()) {
  if (!(near_clip >= 0.1) || !(far_clip > near_clip))
    throw std::invalid_argument("renderer: need 0.1 <= near_clip < far_clip");
  using namespace mrpt::opengl;
  impl_->scene = COpenGLScene::Create();
  auto flat = CSetOfTriangles::Create();
  flat->enableLight(false);  // shading is baked into the colours (geometry.cpp)
  std::vector<CSetOfTexturedTriangles::Ptr> textured(g.textures.size());
  for (std::size_t i = 0; i < g.textures.size(); ++i) {
    textured[i] = CSetOfTexturedTriangles::Create();
    textured[i]->enableLight(false);
    textured[i]->assignImage(mrpt::img::CImage(g.textures[i], mrpt::img::DEEP_COPY));
  }
  for (const auto& t : g.triangles) {
    TTriangle tri;
    for (int k = 0; k < 3; ++k) tri.vertices[k] = vertex(t.v[k], t.uv[k], t.color);
    tri.computeNormals();
    if (t.texture >= 0)
      textured[static_cast<std::size_t>(t.texture)]->insertTriangle(tri);
    else
      flat->insertTriangle(tri);
  }
  impl_->scene->insert(flat);
  for (auto& t : textured) impl_->scene->insert(t);
  auto vp = impl_->scene->getViewport();
  vp->setViewportClipDistances(float(near_clip), float(far_clip));
  vp->setCustomBackgroundColor(mrpt::img::TColorf(float(g.background.r), float(g.background.g), float(g.background.b)));
}

SceneRenderer::~SceneRenderer() = default;

cv::Mat SceneRenderer::render(const PinholeIntrinsics& K, const Eigen::Isometry3d& T_world_optical) {
  auto& slot = impl_->renderers[{K.width, K.height}];
  if (!slot) slot = std::make_unique<mrpt::opengl::CFBORender>(K.width, K.height);
  mrpt::img::TCamera cam;
  cam.ncols = static_cast<uint32_t>(K.width);
  cam.nrows = static_cast<uint32_t>(K.height);
  cam.fx(K.fx);
  cam.fy(K.fy);
  // MRPT's pinhole projection puts pixel centres at half-integers (OpenGL); ROS/OpenCV
  // put them at integers. Shift the principal point by half a pixel so that the published
  // K is exact (test_camera_projection checks this to a tenth of a pixel).
  cam.cx(K.cx + 0.5);
  cam.cy(K.cy + 0.5);
  auto& c = slot->getCamera(*impl_->scene);
  c.setProjectiveFromPinhole(cam);
  c.set6DOFMode(true);
  // MRPT's camera pose has the same axes as the optical frame (+Z forward, +X right, +Y down)
  const Eigen::Matrix3d R = T_world_optical.linear();
  const Eigen::Vector3d t = T_world_optical.translation();
  mrpt::math::CMatrixDouble33 Rm;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rm(i, j) = R(i, j);
  c.setPose(mrpt::poses::CPose3D(Rm, mrpt::math::CVectorFixedDouble<3>({t.x(), t.y(), t.z()})));
  slot->render_RGB(*impl_->scene, impl_->frame);
  // CImage holds BGR like OpenCV; return an owned copy
  return impl_->frame.asCvMat<cv::Mat>(mrpt::img::SHALLOW_COPY).clone();
}

}  // namespace vs_nav_sim
