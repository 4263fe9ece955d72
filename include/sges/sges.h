// The core library in one include: strategies, objectives, the optimisation loop, evaluators, the benchmark
// functions, checkpoints and histories. The RL trainer (sges/rl/), the MuJoCo tasks (sges/mujoco/, target
// sges::mujoco) and the MPI evaluator (sges/mpi/, target sges::mpi) have headers of their own.
#pragma once

#include "sges/checkpoint.h"
#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/driver.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/history_csv.h"
#include "sges/loop/loop.h"
#include "sges/loop/observer.h"
#include "sges/loop/stop_rules.h"
#include "sges/objective.h"
#include "sges/problems/functions.h"
#include "sges/strategy.h"
