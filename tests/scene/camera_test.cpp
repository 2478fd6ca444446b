// Projections against numbers worked out by hand from COLMAP's formulas (written out below),
// never by calling the code under test.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scene/camera.h"

namespace utx::scene {
namespace {

Camera identity_camera(const Intrinsics& in) { return Camera(in, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()); }

Intrinsics make(CameraModel model, double fx, double fy, double cx, double cy, double k1 = 0, double k2 = 0, double p1 = 0,
                double p2 = 0) {
  Intrinsics in;
  in.model = model;
  in.width = 1000;
  in.height = 800;
  in.fx = fx, in.fy = fy, in.cx = cx, in.cy = cy, in.k1 = k1, in.k2 = k2, in.p1 = p1, in.p2 = p2;
  return in;
}

// The point (1, -2, 10): normalised (u, v) = (0.1, -0.2), r^2 = 0.05.
const Eigen::Vector3d kPoint(1.0, -2.0, 10.0);

TEST(CameraProjection, SimplePinhole) {
  Eigen::Vector2d px;
  ASSERT_TRUE(identity_camera(make(CameraModel::SimplePinhole, 500, 500, 400, 300)).project(kPoint, px));
  EXPECT_NEAR(px.x(), 500 * 0.1 + 400, 1e-9);   // 450
  EXPECT_NEAR(px.y(), 500 * -0.2 + 300, 1e-9);  // 200
}

TEST(CameraProjection, PinholeUsesBothFocalLengths) {
  Eigen::Vector2d px;
  ASSERT_TRUE(identity_camera(make(CameraModel::Pinhole, 500, 600, 400, 300)).project(kPoint, px));
  EXPECT_NEAR(px.x(), 450.0, 1e-9);
  EXPECT_NEAR(px.y(), 180.0, 1e-9);  // 600 * -0.2 + 300
}

TEST(CameraProjection, SimpleRadial) {
  // factor = 1 + k r^2 = 1 + 0.1 * 0.05 = 1.005 -> (0.1005, -0.201)
  Eigen::Vector2d px;
  ASSERT_TRUE(identity_camera(make(CameraModel::SimpleRadial, 500, 500, 400, 300, 0.1)).project(kPoint, px));
  EXPECT_NEAR(px.x(), 500 * 0.1005 + 400, 1e-9);  // 450.25
  EXPECT_NEAR(px.y(), 500 * -0.201 + 300, 1e-9);  // 199.5
}

TEST(CameraProjection, Radial) {
  // factor = 1 + 0.1 * 0.05 - 0.2 * 0.0025 = 1.0045 -> (0.10045, -0.2009)
  Eigen::Vector2d px;
  ASSERT_TRUE(identity_camera(make(CameraModel::Radial, 500, 500, 400, 300, 0.1, -0.2)).project(kPoint, px));
  EXPECT_NEAR(px.x(), 450.225, 1e-9);
  EXPECT_NEAR(px.y(), 199.55, 1e-9);
}

TEST(CameraProjection, OpenCVWithTangentialTerms) {
  // k1 = 0.1, k2 = -0.2, p1 = 0.01, p2 = -0.02; u = 0.1, v = -0.2, r^2 = 0.05, uv = -0.02.
  // radial = 0.0045; du = 0.1*0.0045 + 2*0.01*(-0.02) + (-0.02)*(0.05 + 2*0.01) = 0.00045 - 0.0004 - 0.0014 = -0.00135
  // dv = -0.2*0.0045 + 2*(-0.02)*(-0.02) + 0.01*(0.05 + 2*0.04) = -0.0009 + 0.0008 + 0.0013 = 0.0012
  Eigen::Vector2d px;
  ASSERT_TRUE(identity_camera(make(CameraModel::OpenCV, 500, 600, 400, 300, 0.1, -0.2, 0.01, -0.02)).project(kPoint, px));
  EXPECT_NEAR(px.x(), 500 * (0.1 - 0.00135) + 400, 1e-9);   // 449.325
  EXPECT_NEAR(px.y(), 600 * (-0.2 + 0.0012) + 300, 1e-9);   // 180.72
}

TEST(CameraProjection, PoseIsWorldToCamera) {
  // Rotation of 90 degrees about z: x_cam = R x_world + t with R = [[0,-1,0],[1,0,0],[0,0,1]].
  Eigen::Matrix3d R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Vector3d t(0.5, 0.0, 2.0);
  const Camera cam(make(CameraModel::SimplePinhole, 100, 100, 50, 40), R, t);
  // world (2, 1, 8) -> cam (-1 + 0.5, 2, 10) = (-0.5, 2, 10) -> (100*-0.05 + 50, 100*0.2 + 40)
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.project(Eigen::Vector3d(2, 1, 8), px));
  EXPECT_NEAR(px.x(), 45.0, 1e-9);
  EXPECT_NEAR(px.y(), 60.0, 1e-9);
  // centre = -R^T t = -(0*0.5 + 1*0, -1*0.5 + 0, 2) = (0, 0.5, -2)
  EXPECT_NEAR((cam.center() - Eigen::Vector3d(0, 0.5, -2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(cam.depth(Eigen::Vector3d(2, 1, 8)), 10.0, 1e-12);
}

TEST(CameraProjection, PointsBehindTheCameraAreRejected) {
  Eigen::Vector2d px;
  const Camera cam = identity_camera(make(CameraModel::Pinhole, 500, 500, 400, 300));
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0, 0, -1), px));
  EXPECT_FALSE(cam.project(Eigen::Vector3d(1, 1, 0), px));
}

TEST(CameraUndistort, InvertsEveryModelAcrossTheImage) {
  const Intrinsics models[] = {make(CameraModel::SimpleRadial, 500, 500, 400, 300, -0.15),
                               make(CameraModel::Radial, 500, 500, 400, 300, 0.1, -0.05),
                               make(CameraModel::OpenCV, 500, 520, 400, 300, -0.2, 0.05, 0.002, -0.003)};
  for (const Intrinsics& in : models) {
    for (double u = -0.6; u <= 0.6; u += 0.2) {
      for (double v = -0.5; v <= 0.5; v += 0.25) {
        const Eigen::Vector2d p(u, v);
        const Eigen::Vector2d back = in.undistort(in.distort(p));
        EXPECT_NEAR((back - p).norm(), 0.0, 1e-10) << to_string(in.model) << " at " << u << ", " << v;
      }
    }
  }
}

TEST(CameraUnproject, RayThroughPixelHitsTheProjectedPoint) {
  const Camera cam(make(CameraModel::OpenCV, 500, 520, 400, 300, -0.2, 0.05, 0.002, -0.003),
                   Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), Eigen::Vector3d(1, -2, 3));
  const Eigen::Vector3d world(2.0, 1.0, 12.0);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.project(world, px));
  const Eigen::Vector3d dir = cam.unproject_direction(px);
  const Eigen::Vector3d expected = (world - cam.center()).normalized();
  EXPECT_NEAR((dir - expected).norm(), 0.0, 1e-9);
}

TEST(CameraModelNames, MatchColmap) {
  CameraModel m;
  ASSERT_TRUE(camera_model_from_string("SIMPLE_RADIAL", m));
  EXPECT_EQ(m, CameraModel::SimpleRadial);
  ASSERT_TRUE(camera_model_from_string("OPENCV", m));
  EXPECT_EQ(m, CameraModel::OpenCV);
  EXPECT_FALSE(camera_model_from_string("FISHEYE", m));
  EXPECT_STREQ(to_string(CameraModel::SimplePinhole), "SIMPLE_PINHOLE");
}

}  // namespace
}  // namespace utx::scene
