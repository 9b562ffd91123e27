#include "tools/bench/fcl_peer.hpp"

#include <algorithm>
#include <limits>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace tools::bench {

struct FclPeer::Impl {
  double k_m = 0;
  std::size_t triangles = 0;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> solids;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> spheres;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> inflated;
  fcl::DynamicAABBTreeCollisionManagerd solid_manager;
  fcl::DynamicAABBTreeCollisionManagerd sphere_manager;
};

namespace {

fcl::Transform3d ToTransform(const PeerSolid& s) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  fcl::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = s.rotation[i][j];
  }
  t.linear() = r;
  t.translation() = fcl::Vector3d(s.translation_m.x, s.translation_m.y, s.translation_m.z);
  return t;
}

std::shared_ptr<fcl::CollisionGeometryd> Geometry(const PeerSolid& s, std::size_t& triangles) {
  switch (s.shape) {
    case PeerSolid::Shape::kBox: return std::make_shared<fcl::Boxd>(s.size_m.x, s.size_m.y, s.size_m.z);
    case PeerSolid::Shape::kCylinder: return std::make_shared<fcl::Cylinderd>(s.size_m.x, s.size_m.z);
    case PeerSolid::Shape::kMesh: {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points;
      std::vector<fcl::Triangle> tris;
      points.reserve(s.triangles.size() * 3);
      for (const mesh::Triangle& t : s.triangles) {
        const std::size_t base = points.size();
        for (const Vec3& v : {t.a, t.b, t.c}) points.emplace_back(v.x, v.y, v.z);
        tris.emplace_back(base, base + 1, base + 2);
      }
      bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size()));
      bvh->addSubModel(points, tris);
      bvh->endModel();
      triangles += tris.size();
      return bvh;
    }
  }
  return nullptr;
}

}  // namespace

FclPeer::FclPeer(const Scene& scene, const std::vector<PeerSolid>& solids, double k_m)
    : impl_(std::make_unique<Impl>()) {
  impl_->k_m = k_m;
  for (const PeerSolid& s : solids) {
    const fcl::Transform3d tf = s.shape == PeerSolid::Shape::kMesh ? fcl::Transform3d::Identity() : ToTransform(s);
    auto obj = std::make_unique<fcl::CollisionObjectd>(Geometry(s, impl_->triangles), tf);
    obj->computeAABB();
    impl_->solid_manager.registerObject(obj.get());
    impl_->solids.push_back(std::move(obj));
  }
  impl_->solid_manager.setup();
  const core::ManipulatorModel& model = scene.tables.model;
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    for (std::uint32_t s = 0; s < model.links[l].sphere_count; ++s) {
      const double r = model.links[l].spheres[s].radius_um * 1e-6;
      impl_->spheres.push_back(
          std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(r), fcl::Transform3d::Identity()));
      impl_->inflated.push_back(std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(r + k_m),
                                                                        fcl::Transform3d::Identity()));
      impl_->inflated.back()->computeAABB();
      impl_->sphere_manager.registerObject(impl_->inflated.back().get());
    }
  }
  impl_->sphere_manager.setup();
}

FclPeer::~FclPeer() = default;

std::size_t FclPeer::solid_count() const { return impl_->solids.size(); }
std::size_t FclPeer::triangle_count() const { return impl_->triangles; }

namespace {

void Move(std::vector<std::unique_ptr<fcl::CollisionObjectd>>& objects, const std::vector<WorldSphere>& spheres) {
  const std::size_t n = std::min(spheres.size(), objects.size());
  for (std::size_t i = 0; i < n; ++i) {
    objects[i]->setTranslation(fcl::Vector3d(spheres[i].centre_m.x, spheres[i].centre_m.y, spheres[i].centre_m.z));
    objects[i]->computeAABB();
  }
}

}  // namespace

void FclPeer::Place(const std::vector<WorldSphere>& spheres) {
  Move(impl_->spheres, spheres);
  Move(impl_->inflated, spheres);
  impl_->sphere_manager.update();
}

void FclPeer::Distances(std::vector<double>& out_m) const {
  out_m.assign(impl_->spheres.size(), std::numeric_limits<double>::infinity());
  fcl::DistanceRequestd request;
  for (std::size_t i = 0; i < impl_->spheres.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& solid : impl_->solids) {
      fcl::DistanceResultd result;
      fcl::distance(impl_->spheres[i].get(), solid.get(), request, result);
      // FCL reports a negative value (or -1) for objects in collision.
      best = std::min(best, std::max(result.min_distance, 0.0));
    }
    out_m[i] = best;
  }
}

bool FclPeer::InflatedCollides() const {
  fcl::DefaultCollisionData<double> data;
  data.request.num_max_contacts = 1;
  impl_->sphere_manager.collide(const_cast<fcl::DynamicAABBTreeCollisionManagerd*>(&impl_->solid_manager), &data,
                                fcl::DefaultCollisionFunction<double>);
  return data.result.isCollision();
}

bool FclPeer::PlaceAndCheck(const std::vector<WorldSphere>& spheres) {
  Move(impl_->inflated, spheres);
  impl_->sphere_manager.update();
  return InflatedCollides();
}

}  // namespace tools::bench
