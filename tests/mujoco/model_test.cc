// The six MJCF models: they load cleanly under MuJoCo 2.2.2 and have the reference's sizes and masses.
#include "sges/mujoco/model.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "mujoco_test_support.h"
#include "sges/mujoco/error.h"

namespace sges::mujoco {
namespace {

using testing::MujocoTest;

struct ModelFacts {
  const char* file;
  int nq, nv, nu, nbody, njnt, ngeom;
  double total_mass;  // MuJoCo 2.2.2 value from the reference.
  double mass_tol;    // Half a unit in the last digit the reference states.
  double timestep;
  int integrator;
};

const ModelFacts kFacts[] = {
    {"half_cheetah.xml", 9, 9, 6, 8, 9, 9, 14.0, 0.5e-3, 0.01, mjINT_EULER},
    {"swimmer.xml", 5, 5, 2, 4, 5, 4, 106.8, 0.05, 0.01, mjINT_RK4},
    {"ant.xml", 15, 14, 8, 14, 9, 14, 0.911, 0.5e-3, 0.01, mjINT_RK4},
    {"humanoid.xml", 24, 23, 17, 14, 18, 18, 42.12, 0.5e-2, 0.003, mjINT_RK4},
    {"hopper.xml", 6, 6, 3, 5, 6, 5, 15.82, 0.5e-2, 0.002, mjINT_RK4},
    {"walker2d.xml", 9, 9, 6, 8, 9, 8, 23.68, 0.5e-2, 0.002, mjINT_RK4},
};

double TotalMass(const mjModel* m) {
  double total = 0.0;
  for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
  return total;
}

class ModelTest : public MujocoTest {};

TEST_F(ModelTest, EveryModelLoadsWithoutWarningAndHasTheReferenceSizesAndMass) {
  for (const ModelFacts& f : kFacts) {
    SCOPED_TRACE(f.file);
    std::string warning = "not cleared";
    ModelPtr model = LoadModel(FindModelFile(f.file), &warning);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(warning, "");
    const mjModel* m = model.get();
    EXPECT_EQ(m->nq, f.nq);
    EXPECT_EQ(m->nv, f.nv);
    EXPECT_EQ(m->nu, f.nu);
    EXPECT_EQ(m->nbody, f.nbody);
    EXPECT_EQ(m->njnt, f.njnt);
    EXPECT_EQ(m->ngeom, f.ngeom);
    EXPECT_NEAR(TotalMass(m), f.total_mass, f.mass_tol);
    EXPECT_DOUBLE_EQ(m->opt.timestep, f.timestep);
    EXPECT_EQ(m->opt.integrator, f.integrator);
    EXPECT_EQ(m->nsensor, 0) << "a force sensor would make MuJoCo compute cfrc_ext";
    EXPECT_EQ(m->body_mass[0], 0.0);
  }
}

TEST_F(ModelTest, HalfCheetahBodyMassesAreThoseOfMujoco222) {
  ModelPtr m = LoadModelFile("half_cheetah.xml");
  const std::vector<double> expected = {6.250, 1.544, 1.587, 1.095, 1.438, 1.201, 0.885};
  for (int b = 1; b < m->nbody; ++b) EXPECT_NEAR(m->body_mass[b], expected[b - 1], 0.5e-3) << "body " << b;
  const std::vector<double> gears = {120, 90, 60, 120, 60, 30};
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(m->actuator_gear[6 * i], gears[i]);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.iterations, 100);
  EXPECT_EQ(m->opt.cone, mjCONE_PYRAMIDAL);
  for (int g = 1; g < m->ngeom; ++g) EXPECT_DOUBLE_EQ(m->geom_size[3 * g], 0.046);
}

TEST_F(ModelTest, SwimmerLinksWeigh35Point60AndHaveNoContacts) {
  ModelPtr m = LoadModelFile("swimmer.xml");
  for (int b = 1; b < m->nbody; ++b) EXPECT_NEAR(m->body_mass[b], 35.60, 0.5e-2);
  EXPECT_EQ(m->opt.collision, mjCOL_PAIR);
  EXPECT_EQ(m->npair, 0);
  EXPECT_DOUBLE_EQ(m->opt.density, 4000.0);
  EXPECT_DOUBLE_EQ(m->opt.viscosity, 0.1);
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(m->actuator_gear[6 * i], 150.0);
}

TEST_F(ModelTest, AntTorsoWeighs0Point327AndMotorsFollowTheGymOrder) {
  ModelPtr m = LoadModelFile("ant.xml");
  EXPECT_NEAR(m->body_mass[1], 0.327, 0.5e-3);
  EXPECT_DOUBLE_EQ(m->qpos0[2], 0.75);
  const char* order[] = {"hip_4", "ankle_4", "hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3"};
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_EQ(m->actuator_trnid[2 * i], mj_name2id(m.get(), mjOBJ_JOINT, order[i])) << order[i];
    EXPECT_EQ(m->actuator_gear[6 * i], 150.0);
  }
}

TEST_F(ModelTest, HumanoidUsesPgsWithFiftyIterationsAndControlRangePointFour) {
  ModelPtr m = LoadModelFile("humanoid.xml");
  EXPECT_EQ(m->opt.solver, mjSOL_PGS);
  EXPECT_EQ(m->opt.iterations, 50);
  EXPECT_EQ(m->ntendon, 2);
  EXPECT_DOUBLE_EQ(m->qpos0[2], 1.4);
  const std::vector<double> gears = {100, 100, 100, 100, 100, 300, 200, 100, 100,
                                     300, 200, 25,  25,  25,  25,  25,  25};
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_EQ(m->actuator_gear[6 * i], gears[i]) << i;
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i], -0.4);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], 0.4);
  }
}

TEST_F(ModelTest, HopperAndWalkerStartWithRootzAtItsReference) {
  for (const char* file : {"hopper.xml", "walker2d.xml"}) {
    ModelPtr m = LoadModelFile(file);
    EXPECT_DOUBLE_EQ(m->qpos0[1], 1.25) << file;
    for (int i = 0; i < m->nu; ++i) EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], 1.0) << file;
  }
}

// Gym 0.15.3's joint ranges (its XML compiled by MuJoCo 2.2.2), in the units its files are written in:
// radians for HalfCheetah, degrees for the others. Root joints are unlimited and not listed.
struct JointRange {
  const char* joint;
  double lo, hi;
};
struct ModelRanges {
  const char* file;
  bool degrees;
  std::vector<JointRange> ranges;
};

const std::vector<ModelRanges>& GymJointRanges() {
  static const std::vector<ModelRanges> ranges = {
      {"half_cheetah.xml",
       false,
       {{"bthigh", -0.52, 1.05},
        {"bshin", -0.785, 0.785},
        {"bfoot", -0.4, 0.785},
        {"fthigh", -1, 0.7},
        {"fshin", -1.2, 0.87},
        {"ffoot", -0.5, 0.5}}},
      {"swimmer.xml", true, {{"rot2", -100, 100}, {"rot3", -100, 100}}},
      {"ant.xml",
       true,
       {{"hip_1", -30, 30},
        {"hip_2", -30, 30},
        {"hip_3", -30, 30},
        {"hip_4", -30, 30},
        {"ankle_1", 30, 70},
        {"ankle_4", 30, 70},
        {"ankle_2", -70, -30},
        {"ankle_3", -70, -30}}},
      {"humanoid.xml",
       true,
       {{"abdomen_z", -45, 45},
        {"abdomen_y", -75, 30},
        {"abdomen_x", -35, 35},
        {"right_hip_x", -25, 5},
        {"left_hip_x", -25, 5},
        {"right_hip_z", -60, 35},
        {"left_hip_z", -60, 35},
        {"right_hip_y", -110, 20},
        {"left_hip_y", -110, 20},
        {"right_knee", -160, -2},
        {"left_knee", -160, -2},
        {"right_shoulder1", -85, 60},
        {"right_shoulder2", -85, 60},
        {"left_shoulder1", -60, 85},
        {"left_shoulder2", -60, 85},
        {"right_elbow", -90, 50},
        {"left_elbow", -90, 50}}},
      {"hopper.xml", true, {{"thigh_joint", -150, 0}, {"leg_joint", -150, 0}, {"foot_joint", -45, 45}}},
      {"walker2d.xml",
       true,
       {{"thigh_joint", -150, 0},
        {"leg_joint", -150, 0},
        {"thigh_left_joint", -150, 0},
        {"leg_left_joint", -150, 0},
        {"foot_joint", -45, 45},
        {"foot_left_joint", -45, 45}}},
  };
  return ranges;
}

TEST_F(ModelTest, EveryJointRangeIsGyms) {
  constexpr double kPi = 3.14159265358979323846;
  for (const ModelRanges& model : GymJointRanges()) {
    SCOPED_TRACE(model.file);
    ModelPtr m = LoadModelFile(model.file);
    // Every limited hinge is in the table, and every joint in the table is a limited hinge.
    int limited_hinges = 0;
    for (int j = 0; j < m->njnt; ++j) limited_hinges += m->jnt_type[j] == mjJNT_HINGE && m->jnt_limited[j];
    EXPECT_EQ(limited_hinges, static_cast<int>(model.ranges.size()));
    for (const JointRange& r : model.ranges) {
      SCOPED_TRACE(r.joint);
      const int j = mj_name2id(m.get(), mjOBJ_JOINT, r.joint);
      ASSERT_GE(j, 0) << "no such joint";
      EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
      EXPECT_TRUE(m->jnt_limited[j]);
      // MuJoCo stores hinge ranges in radians; the compiler converts degrees by pi / 180 in double.
      const double scale = model.degrees ? kPi / 180.0 : 1.0;
      EXPECT_NEAR(m->jnt_range[2 * j], r.lo * scale, 1e-12);
      EXPECT_NEAR(m->jnt_range[2 * j + 1], r.hi * scale, 1e-12);
    }
  }
}

TEST_F(ModelTest, LoadModelFileSharesOneModelPerPath) {
  ModelPtr a = LoadModelFile("hopper.xml");
  ModelPtr b = LoadModelFile("hopper.xml");
  EXPECT_EQ(a.get(), b.get());
}

TEST_F(ModelTest, AMissingModelFileThrowsLoadErrorNamingThePath) {
  const std::string path = "/nonexistent/sges/no_such_model.xml";
  try {
    LoadModel(path);
    FAIL() << "no exception";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  try {
    FindModelFile("no_such_model.xml");
    FAIL() << "no exception";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_model.xml"), std::string::npos) << e.what();
  }
}

TEST_F(ModelTest, AnInvalidModelThrowsLoadErrorWithMujocosMessage) {
  const std::string path = ::testing::TempDir() + "/sges_invalid_model.xml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("<mujoco><worldbody><body pos=\"0.13/2 0 0.1\"><geom size=\"1\"/></body></worldbody></mujoco>",
             f);
  std::fclose(f);
  try {
    LoadModel(path);
    FAIL() << "no exception";
  } catch (const LoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("pos"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST_F(ModelTest, SgesModelDirIsSearchedFirst) {
  const char* dir = std::getenv("SGES_MODEL_DIR");
  if (dir == nullptr) GTEST_SKIP() << "SGES_MODEL_DIR is not set (CTest sets it)";
  EXPECT_EQ(FindModelFile("ant.xml"), std::string(dir) + "/ant.xml");
  EXPECT_EQ(FindModelFile("./ant.xml"), "./ant.xml") << "names with a '/' are used as given";
}

}  // namespace
}  // namespace sges::mujoco
