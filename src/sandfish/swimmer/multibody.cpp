#include "sandfish/swimmer/multibody.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <btBulletDynamicsCommon.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sandfish/errors.hpp"
#include "sandfish/linalg.hpp"

namespace sandfish::swimmer {

namespace {
btVector3 bt(const V3& v) { return btVector3(v[0], v[1], v[2]); }
V3 arr(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
using sandfish::cross;

// A joint motor: the velocity and position target of btMultiBodyJointMotor
// (the same row, right-hand side and bounds), with the reaction on no second
// body. Bullet's motor names its own multibody again as body B, with a zero
// Jacobian, so every row costs a second articulated-body pass and a second
// dot product per element of the MLCP matrix, both on that zero Jacobian:
// about half of the solver's work for the swimmer's 59 motors
// (docs/benchmark.md, 'The multibody's motors'). A joint coordinate's
// Jacobian already holds both sides of the joint, so the impulses and
// velocities are the same numbers. What body B also carried, the Cartesian
// reaction torque on the parent link, only joint feedback reads (a
// constraint pass of the articulated-body algorithm), which the swimmer
// does not use.
class JointMotor : public btMultiBodyConstraint {
 public:
  JointMotor(btMultiBody* body, int link, btScalar max_impulse)
      : btMultiBodyConstraint(body, nullptr, link, body->getLink(link).m_parent, 1, true,
                              MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
    m_maxAppliedImpulse = max_impulse;
  }
  // Bullet's motor with kp and kd both 1 (setPositionTarget(q, 1),
  // setVelocityTarget(v, 1)), erp 1 and no clamp on the right-hand side.
  void set_target(btScalar position, btScalar velocity) {
    position_ = position;
    velocity_ = velocity;
  }
  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();  // zeroes the Jacobian
    jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override { return island(m_linkA); }
  int getIslandIdB() const override { return island(m_linkB); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    // The world's fixed body stands for body B: no mass, no velocity. Bullet
    // makes it for every island's colliders (each link has one).
    if (data.m_fixedBodyId < 0)
      throw std::logic_error("swimmer: Bullet's solver has no fixed body for the joint motors");
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    row.m_angularComponentA.setZero();  // read against the fixed body's side of other rows
    const btScalar q = m_bodyA->getJointPosMultiDof(m_linkA)[0];
    const btScalar qd = m_bodyA->getJointVelMultiDof(m_linkA)[0];
    // The motor's target velocity: the rate that closes the position error
    // in one step, plus the velocity error (Bullet's, term by term).
    const btScalar kp = 1, kd = 1, erp = 1;
    const btScalar closing = erp * (position_ - q) / info.m_timeStep;
    const btScalar rhs = kp * closing + qd + kd * (velocity_ - qd);
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(row, data, jacobianA(0), nullptr, zero, zero, zero, zero, 0, info,
                            -m_maxAppliedImpulse, m_maxAppliedImpulse, false, 1, false, rhs);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    row.m_contactNormal1.setZero();
    row.m_contactNormal2.setZero();
    const btMultibodyLink& L = m_bodyA->getLink(m_linkA);
    const btVector3 axis = quatRotate(L.m_cachedWorldTransform.getRotation(), L.m_axes[0].m_topVec);
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
  }
  void debugDraw(btIDebugDraw*) override {}

 private:
  int island(int link) const {
    const btMultiBodyLinkCollider* c =
        link < 0 ? m_bodyA->getBaseCollider() : m_bodyA->getLink(link).m_collider;
    return c ? c->getIslandTag() : -1;
  }
  btScalar position_ = 0, velocity_ = 0;
};

// Bullet's MLCP solver, with the matrix of rows like JointMotor's (one
// multibody, no body B) built from each row's non-zero Jacobian entries.
// Bullet forms every element as a dot product over all 68 degrees of
// freedom (6 + 62), where a joint coordinate's Jacobian has one non-zero
// entry. Summed from +0 in the same order, the products of the zero entries
// add nothing, not even a zero's sign, so the sum over the non-zero entries
// is the same number; the terms of the second body (the world's fixed
// body) are Bullet's, as written. Any other row falls back to Bullet's.
class MotorMlcpSolver : public btMultiBodyMLCPConstraintSolver {
 public:
  using btMultiBodyMLCPConstraintSolver::btMultiBodyMLCPConstraintSolver;

 protected:
  void createMLCPFast(const btContactSolverInfo& info) override {
    createMLCPFastRigidBody(info);
    const int n = m_multiBodyAllConstraintPtrArray.size();
    if (n == 0) return;
    const btMultiBody* mb = m_multiBodyAllConstraintPtrArray[0]->m_multiBodyA;
    for (int i = 0; i < n; ++i) {
      const btMultiBodySolverConstraint& c = *m_multiBodyAllConstraintPtrArray[i];
      if (!mb || c.m_multiBodyA != mb || c.m_multiBodyB) {
        createMLCPFastMultiBody(info);
        return;
      }
    }
    const int ndof = mb->getNumDofs() + 6;
    // Each row's non-zero Jacobian entries, in order.
    nz_start_.assign(1, 0);
    nz_.clear();
    for (int i = 0; i < n; ++i) {
      const btScalar* jac = &m_data.m_jacobians[m_multiBodyAllConstraintPtrArray[i]->m_jacAindex];
      for (int k = 0; k < ndof; ++k)
        if (jac[k] != 0) nz_.push_back(k);
      nz_start_.push_back(static_cast<int>(nz_.size()));
    }
    const auto dot_a = [&](const btMultiBodySolverConstraint& row, int j) {
      const btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
      const btScalar* jac = &m_data.m_jacobians[m_multiBodyAllConstraintPtrArray[j]->m_jacAindex];
      btScalar r = 0;
      for (int q = nz_start_[j]; q < nz_start_[j + 1]; ++q) r += delta[nz_[q]] * jac[nz_[q]];
      return r;
    };
    const auto inv_mass = [&](int solver_body) -> btScalar {
      const btSolverBody& b = m_tmpSolverBodyPool[solver_body];
      return b.m_originalBody ? b.m_originalBody->getInvMass() : 0.0;
    };
    m_multiBodyB.resize(n);
    m_multiBodyB.setZero();
    m_multiBodyLo.resize(n);
    m_multiBodyHi.resize(n);
    m_multiBodyA.resize(n, n);
    for (int i = 0; i < n; ++i) {
      const btMultiBodySolverConstraint& c = *m_multiBodyAllConstraintPtrArray[i];
      if (!btFuzzyZero(c.m_jacDiagABInv)) m_multiBodyB[i] = c.m_rhs / c.m_jacDiagABInv;
      m_multiBodyLo[i] = c.m_lowerLimit;
      m_multiBodyHi[i] = c.m_upperLimit;
      btScalar diag = 0;
      diag += dot_a(c, i);
      diag += c.m_relpos2CrossNormal.dot(c.m_angularComponentB) + inv_mass(c.m_solverBodyIdB);
      m_multiBodyA.setElem(i, i, diag);
      for (int j = i + 1; j < n; ++j) {
        const btMultiBodySolverConstraint& o = *m_multiBodyAllConstraintPtrArray[j];
        btScalar a = 0;
        a += dot_a(c, j);
        // The other row's body B (the fixed body) against this row's bodies.
        if (o.m_solverBodyIdB == c.m_solverBodyIdA)
          a += o.m_relpos2CrossNormal.dot(c.m_angularComponentA) +
               o.m_contactNormal2.dot(c.m_contactNormal1) * inv_mass(c.m_solverBodyIdA);
        else if (o.m_solverBodyIdB == c.m_solverBodyIdB)
          a += o.m_relpos2CrossNormal.dot(c.m_angularComponentB) +
               o.m_contactNormal2.dot(c.m_contactNormal2) * inv_mass(c.m_solverBodyIdB);
        m_multiBodyA.setElem(i, j, a);
        m_multiBodyA.setElem(j, i, a);
      }
    }
    for (int i = 0; i < n; ++i)
      m_multiBodyA.setElem(i, i, m_multiBodyA(i, i) + info.m_globalCfm / info.m_timeStep);
    m_multiBodyX.resize(n);
    for (int i = 0; i < n; ++i)
      m_multiBodyX[i] = (info.m_solverMode & SOLVER_USE_WARMSTARTING)
                            ? btScalar(m_multiBodyAllConstraintPtrArray[i]->m_appliedImpulse)
                            : btScalar(0);
  }

 private:
  std::vector<int> nz_start_, nz_;
};
}  // namespace

struct Swimmer::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btDantzigSolver dantzig;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> mb;
  // motors[k-1] drives joint k: JointMotor, or with solver mlcp_bullet
  // Bullet's own btMultiBodyJointMotor (bullet_motors).
  std::vector<std::unique_ptr<btMultiBodyConstraint>> motors;
  bool bullet_motors = false;
  // Bullet solves multibody constraints per simulation island, and islands
  // come from colliders: every link gets one that collides with nothing.
  btSphereShape marker{1e-3};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  btQuaternion base_rot;
};

Swimmer::Swimmer(const SwimmerConfig& cfg)
    : impl_(std::make_unique<Impl>()),
      cfg_(cfg),
      gait_(cfg.gait, cfg.body.length, static_cast<int>(cfg.body.segments.size())),
      n_(static_cast<int>(cfg.body.segments.size())) {
  if (n_ < 2) throw SceneError({}, "swimmer.segments", "a swimmer needs at least 2 segments");
  auto& I = *impl_;
  if (cfg.solver == "mlcp")
    I.solver = std::make_unique<MotorMlcpSolver>(&I.dantzig);
  else if (cfg.solver == "mlcp_bullet")
    I.solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(&I.dantzig);
  else
    I.solver = std::make_unique<btMultiBodyConstraintSolver>();
  I.bullet_motors = cfg.solver == "mlcp_bullet";
  I.world = std::make_unique<btMultiBodyDynamicsWorld>(&I.dispatcher, &I.broadphase, I.solver.get(),
                                                       &I.config);
  I.world->setGravity(bt(cfg.gravity));
  I.world->getSolverInfo().m_numIterations = cfg.solver_iterations;
  I.world->getSolverInfo().m_globalCfm = 0;

  // Plane frame: forward ex (down-slope for an incline), lateral ey, normal ez.
  const double inc = cfg.incline_deg * std::numbers::pi / 180;
  I.base_rot = btQuaternion(btVector3(0, 1, 0), inc);
  const btMatrix3x3 R(I.base_rot);
  const double hd = cfg.heading_deg * std::numbers::pi / 180;
  ex_ = arr(R * btVector3(std::cos(hd), std::sin(hd), 0));
  ey_ = arr(R * btVector3(-std::sin(hd), std::cos(hd), 0));
  normal_ = arr(R * btVector3(0, 0, 1));

  // Initial shape: the chain on the wave at gait time 0.
  const auto P = gait_.vertices(0);
  const auto theta = gait_.segment_angles(0);
  const auto beta = gait_.joint_angles(0);
  const auto& segs = cfg.body.segments;

  // Bullet link 0 is the middle segment (the heaviest, slowest part: Bullet's
  // first-order joint-space integration drifts least when the planar joint sits
  // there); the chain branches from it to the snout and to the tail.
  const int root = n_ / 2;
  link_of_.assign(n_, 0);
  int next = 1;
  for (int k = root + 1; k < n_; ++k) link_of_[k] = next++;
  for (int k = root - 1; k >= 0; --k) link_of_[k] = next++;
  I.mb = std::make_unique<btMultiBody>(n_, 1.0, btVector3(1, 1, 1), true, false);
  I.mb->setBasePos(bt(cfg.origin));
  I.mb->setWorldToBaseRot(I.base_rot.inverse());
  for (int k = 0; k < n_; ++k) {
    const auto& s = segs[k];
    mass_ += s.mass;
    if (std::abs(s.Ixy) > 1e-9 * s.Izz || std::abs(s.Ixz) > 1e-9 * s.Izz ||
        std::abs(s.Iyz) > 1e-9 * s.Izz)
      throw IoError("segment " + std::to_string(k) +
                    " has a non-diagonal inertia tensor in body axes; body meshes must be "
                    "symmetric about the y = 0 and z = 0 planes");
    const btVector3 inertia(s.Ixx, s.Iyy, s.Izz);
    if (k == root) {
      // COM of the root segment in the plane frame, rotated by heading.
      const double ax = s.com[0] - s.x0, ay = s.com[1];
      const double px = P[k][0] + ax * std::cos(theta[k]) - ay * std::sin(theta[k]);
      const double py = P[k][1] + ax * std::sin(theta[k]) + ay * std::cos(theta[k]);
      const btVector3 offset(px * std::cos(hd) - py * std::sin(hd),
                             px * std::sin(hd) + py * std::cos(hd), s.com[2]);
      I.mb->setupPlanar(0, s.mass, inertia, -1, btQuaternion(btVector3(0, 0, 1), -(hd + theta[k])),
                        btVector3(0, 0, 1), offset, true);
    } else {
      // Towards the snout the parent is segment k-1 (pivot at x0); towards the tail, k+1 (pivot at
      // x1).
      const int parent = k > root ? k - 1 : k + 1;
      const auto& p = segs[parent];
      const double pivot = k > root ? s.x0 : s.x1;
      const btVector3 parent_to_pivot(pivot - p.com[0], -p.com[1], -p.com[2]);
      const btVector3 pivot_to_com(s.com[0] - pivot, s.com[1], s.com[2]);
      I.mb->setupRevolute(link_of_[k], s.mass, inertia, link_of_[parent],
                          btQuaternion::getIdentity(), btVector3(0, 0, 1), parent_to_pivot,
                          pivot_to_com, true);
    }
  }
  I.mb->finalizeMultiDof();
  for (int j = 1; j < n_; ++j) I.mb->setJointPos(joint_link(j), joint_sign(j) * beta[j - 1]);
  I.mb->setLinearDamping(0);
  I.mb->setAngularDamping(0);
  I.mb->setCanSleep(false);
  I.mb->setMaxCoordinateVelocity(1e9);
  I.mb->setMaxAppliedImpulse(1e9);
  I.mb->setHasSelfCollision(false);
  I.world->addMultiBody(I.mb.get());
  for (int k = -1; k < n_; ++k) {
    auto c = std::make_unique<btMultiBodyLinkCollider>(I.mb.get(), k);
    c->setCollisionShape(&I.marker);
    c->setActivationState(DISABLE_DEACTIVATION);
    I.world->addCollisionObject(c.get(), 0, 0);  // group 0, mask 0: no contacts
    if (k < 0)
      I.mb->setBaseCollider(c.get());
    else
      I.mb->getLink(k).m_collider = c.get();
    I.colliders.push_back(std::move(c));
  }
  for (int j = 1; j < n_; ++j) {
    std::unique_ptr<btMultiBodyConstraint> m;
    if (I.bullet_motors) {
      auto b = std::make_unique<btMultiBodyJointMotor>(I.mb.get(), joint_link(j), 0, 0.0, 1e9);
      b->setErp(1);
      b->setRhsClamp(SIMD_INFINITY);
      m = std::move(b);
    } else {
      m = std::make_unique<JointMotor>(I.mb.get(), joint_link(j), 1e9);
    }
    I.world->addMultiBodyConstraint(m.get());
    I.motors.push_back(std::move(m));
  }
  btAlignedObjectArray<btQuaternion> q;
  btAlignedObjectArray<btVector3> v;
  q.resize(n_ + 1);
  v.resize(n_ + 1);
  I.mb->forwardKinematics(q, v);
  I.mb->updateCollisionObjectWorldTransforms(q, v);
  oop_force_.assign(n_, V3{0, 0, 0});
}

Swimmer::~Swimmer() {
  if (impl_) {
    for (auto& m : impl_->motors) impl_->world->removeMultiBodyConstraint(m.get());
    for (auto& c : impl_->colliders) impl_->world->removeCollisionObject(c.get());
    impl_->world->removeMultiBody(impl_->mb.get());
  }
}

void Swimmer::add_external(int k, const V3& f, const V3& t) {
  // In-plane force and the torque about the normal go to Bullet.
  const double fn = dot(f, normal_), tn = dot(t, normal_);
  const V3 f_in{f[0] - fn * normal_[0], f[1] - fn * normal_[1], f[2] - fn * normal_[2]};
  const V3 t_n{tn * normal_[0], tn * normal_[1], tn * normal_[2]};
  impl_->mb->addLinkForce(link_of_[k], bt(f_in));
  impl_->mb->addLinkTorque(link_of_[k], bt(t_n));
  oop_force_[k] = {fn * normal_[0], fn * normal_[1], fn * normal_[2]};
}

void Swimmer::step() {
  const double t_next = time_ + cfg_.dt;
  const auto target = gait_.joint_angles(gait_time(t_next));
  for (int j = 1; j < n_; ++j) {
    const double q = joint_sign(j) * target[j - 1];
    btMultiBodyConstraint* m = impl_->motors[j - 1].get();
    if (impl_->bullet_motors) {
      static_cast<btMultiBodyJointMotor*>(m)->setPositionTarget(q, 1.0);
      static_cast<btMultiBodyJointMotor*>(m)->setVelocityTarget(0.0, 1.0);
    } else {
      static_cast<JointMotor*>(m)->set_target(q, 0.0);
    }
  }
  impl_->world->stepSimulation(cfg_.dt, 0, cfg_.dt);
  links_.clear();
  time_ = t_next;
  stepped_ = true;
  tau_.assign(n_ - 1, 0.0);
  for (int j = 1; j < n_; ++j)
    tau_[j - 1] = joint_sign(j) * impl_->motors[j - 1]->getAppliedImpulse(0) / cfg_.dt;
}

std::vector<LinkState> Swimmer::links_state() const {
  if (!links_.empty()) return links_;
  const btMultiBody& mb = *impl_->mb;
  btAlignedObjectArray<btVector3> w, v;
  w.resize(n_ + 1);
  v.resize(n_ + 1);
  mb.compTreeLinkVelocities(&w[0], &v[0]);  // link-frame velocities, index = Bullet link + 1
  std::vector<LinkState> out(n_);
  for (int k = 0; k < n_; ++k) {
    LinkState& s = out[k];
    const int b = link_of_[k];
    s.pos = arr(mb.localPosToWorld(b, btVector3(0, 0, 0)));
    const btMatrix3x3 R = mb.localFrameToWorld(b, btMatrix3x3::getIdentity());
    s.axis = arr(R.getColumn(0));
    s.heading = std::atan2(dot(s.axis, ey_), dot(s.axis, ex_));
    s.vel = arr(R * v[b + 1]);
    s.omega = dot(arr(R * w[b + 1]), normal_);
  }
  links_ = out;
  return out;
}

LinkState Swimmer::link(int k) const { return links_state()[k]; }

std::vector<double> Swimmer::joint_angles() const {
  std::vector<double> b(n_ - 1);
  for (int j = 1; j < n_; ++j) b[j - 1] = joint_sign(j) * impl_->mb->getJointPos(joint_link(j));
  return b;
}

std::vector<double> Swimmer::joint_rates() const {
  std::vector<double> b(n_ - 1);
  for (int j = 1; j < n_; ++j) b[j - 1] = joint_sign(j) * impl_->mb->getJointVel(joint_link(j));
  return b;
}

std::vector<double> Swimmer::prescribed_angles(double t) const {
  return gait_.joint_angles(gait_time(t));
}

std::vector<double> Swimmer::joint_torques() const {
  if (!stepped_) return std::vector<double>(n_ - 1, 0.0);  // no constraint rows before a step
  return tau_;
}

void Swimmer::save_state(StateMap& s, const std::string& prefix) const {
  const btMultiBody& mb = *impl_->mb;
  std::vector<double> q, qd;
  for (int b = 0; b < mb.getNumLinks(); ++b) {
    const auto& L = mb.getLink(b);
    for (int k = 0; k < L.m_posVarCount; ++k) q.push_back(mb.getJointPosMultiDof(b)[k]);
    for (int k = 0; k < L.m_dofCount; ++k) qd.push_back(mb.getJointVelMultiDof(b)[k]);
  }
  s.put(prefix + "time", time_);
  s.put(prefix + "stepped", stepped_ ? 1.0 : 0.0);
  s.put(prefix + "joint_position", std::move(q));
  s.put(prefix + "joint_velocity", std::move(qd));
  s.put(prefix + "torque", stepped_ ? tau_ : std::vector<double>(n_ - 1, 0.0));
}

void Swimmer::restore_state(const StateMap& s, const std::string& prefix) {
  links_.clear();
  btMultiBody& mb = *impl_->mb;
  std::size_t nq = 0, nd = 0;
  for (int b = 0; b < mb.getNumLinks(); ++b) {
    nq += mb.getLink(b).m_posVarCount;
    nd += mb.getLink(b).m_dofCount;
  }
  const auto& q = s.vec(prefix + "joint_position", nq);
  const auto& qd = s.vec(prefix + "joint_velocity", nd);
  std::size_t iq = 0, id = 0;
  for (int b = 0; b < mb.getNumLinks(); ++b) {
    mb.setJointPosMultiDof(b, q.data() + iq);
    mb.setJointVelMultiDof(b, qd.data() + id);
    iq += mb.getLink(b).m_posVarCount;
    id += mb.getLink(b).m_dofCount;
  }
  time_ = s.get(prefix + "time");
  stepped_ = s.get(prefix + "stepped") != 0;
  tau_ = s.vec(prefix + "torque", n_ - 1);
  btAlignedObjectArray<btQuaternion> wq;
  btAlignedObjectArray<btVector3> wv;
  wq.resize(n_ + 1);
  wv.resize(n_ + 1);
  mb.forwardKinematics(wq, wv);
  mb.updateCollisionObjectWorldTransforms(wq, wv);
}

Swimmer::Tracking Swimmer::tracking() const {
  const auto a = joint_angles(), p = prescribed_angles(time_);
  Tracking tr;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - p[i]) > tr.error) tr = {std::abs(a[i] - p[i]), static_cast<int>(i) + 1};
  return tr;
}

std::string Swimmer::tracking_failure(const Tracking& tr, double bound, std::uint64_t step) const {
  if (tr.error <= bound) return "";
  return fmt::format(
      "step {}, t = {:.6g} s: joint {} (between segments {} and {}) is {:.3g} rad from its "
      "prescribed angle, beyond swimmer.max_tracking_error = {:g} rad: the motor solver does "
      "not converge; use swimmer.solver: mlcp or more solver_iterations, or a smaller dt",
      step, time_, tr.joint, tr.joint - 1, tr.joint, tr.error, bound);
}

V3 Swimmer::com() const {
  const auto L = links_state();
  V3 c{0, 0, 0};
  for (int k = 0; k < n_; ++k)
    for (int d = 0; d < 3; ++d) c[d] += cfg_.body.segments[k].mass * L[k].pos[d];
  for (double& x : c) x /= mass_;
  return c;
}

V3 Swimmer::momentum() const {
  const auto L = links_state();
  V3 p{0, 0, 0};
  for (int k = 0; k < n_; ++k)
    for (int d = 0; d < 3; ++d) p[d] += cfg_.body.segments[k].mass * L[k].vel[d];
  return p;
}

V3 Swimmer::com_velocity() const {
  V3 p = momentum();
  for (double& x : p) x /= mass_;
  return p;
}

V3 Swimmer::angular_momentum() const {
  const V3 c = com();
  const auto links = links_state();
  V3 L{0, 0, 0};
  for (int k = 0; k < n_; ++k) {
    const auto& s = links[k];
    const auto& g = cfg_.body.segments[k];
    const V3 r{s.pos[0] - c[0], s.pos[1] - c[1], s.pos[2] - c[2]};
    const V3 mv{g.mass * s.vel[0], g.mass * s.vel[1], g.mass * s.vel[2]};
    const V3 rxp = cross(r, mv);
    for (int d = 0; d < 3; ++d) L[d] += rxp[d] + g.Izz * s.omega * normal_[d];
  }
  return L;
}

double Swimmer::kinetic_energy() const {
  const auto links = links_state();
  double e = 0;
  for (int k = 0; k < n_; ++k) {
    const auto& s = links[k];
    const auto& g = cfg_.body.segments[k];
    e += 0.5 * g.mass * dot(s.vel, s.vel) + 0.5 * g.Izz * s.omega * s.omega;
  }
  return e;
}

}  // namespace sandfish::swimmer
