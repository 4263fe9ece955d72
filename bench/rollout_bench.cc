// Rollout throughput of the MuJoCo tasks: full episodes through sges::mujoco against bare mj_step.
//
//   BM_EnvVsBareStep/<task>   one zero-action episode through the environment (Reset, Step with
//                             observation and reward), then the same episode as bare mj_step x frame_skip
//                             from the same reset state (identical trajectory, so identical physics cost).
//                             Counters: env and bare environment steps per second and their ratio.
//   BM_LinearPolicy/<task>    full episodes with a small random linear policy (obs -> action mat-vec).
//   BM_PolicyVsBareStep/<task>  what a training rollout costs per step with each policy, beside the physics:
//                             per iteration one episode as bare mj_step x frame_skip, then the same episode
//                             through rl::RunEpisode (observation filter, statistics, policy, Step) with the
//                             linear policy and with the MLP of 64, 64 tanh units, each at its
//                             InitialParameters. Both start at the action 0 (an MLP's output layer is 0), so
//                             the three follow the same trajectory and differ only by what is computed
//                             around mj_step. Counters: steps per second of each and their ratio to bare,
//                             from the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which time taken by
//                             other processes does not inflate.
//   BM_PolicyAct/<task>/<shape>  the policy's forward pass alone (PolicyNetwork::Act on a random input) at
//                             the task's sizes: linear, and the MLPs 64 and 64, 64.
//   BM_TwoThreads/<task>      the same per-thread workload (independent episodes, one environment per
//                             thread) on 1 and then on 2 threads; counter speedup = throughput(2) /
//                             throughput(1).
//
// Run: sges_rollout_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <time.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sges/core/rng.h"
#include "sges/mujoco/data.h"
#include "sges/mujoco/environments.h"
#include "sges/mujoco/mujoco_env.h"
#include "sges/rl/policy_network.h"
#include "sges/rl/rollout.h"

namespace {

using Clock = std::chrono::steady_clock;
using sges::mujoco::MujocoEnv;

std::unique_ptr<MujocoEnv> MakeEnv(const std::string& name) {
  std::unique_ptr<sges::rl::Environment> env = sges::mujoco::MakeEnvironment(name);
  return std::unique_ptr<MujocoEnv>(static_cast<MujocoEnv*>(env.release()));
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// One zero-action episode through the environment; returns its length.
int EnvEpisode(MujocoEnv& env, std::uint64_t seed, Eigen::VectorXd& obs, const Eigen::VectorXd& zero) {
  env.Reset(seed, obs);
  for (int t = 0; t < env.max_episode_steps(); ++t) {
    if (env.Step(zero, obs).done) return t + 1;
  }
  return env.max_episode_steps();
}

// The same episode with bare MuJoCo calls: reset, the same noisy state, mj_forward, steps x frame_skip.
void BareEpisode(const MujocoEnv& env, mjData* d, std::uint64_t seed, int steps, Eigen::VectorXd& qpos,
                 Eigen::VectorXd& qvel) {
  const mjModel* m = env.model();
  mj_resetData(m, d);
  env.DrawResetState(seed, qpos, qvel);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = qvel[i];
  mj_forward(m, d);
  const int substeps = steps * env.frame_skip();
  for (int i = 0; i < substeps; ++i) mj_step(m, d);
}

void BM_EnvVsBareStep(benchmark::State& state, const std::string& name) {
  std::unique_ptr<MujocoEnv> env = MakeEnv(name);
  sges::mujoco::DataPtr bare = sges::mujoco::MakeData(env->model());
  Eigen::VectorXd obs(env->observation_size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env->action_size());
  Eigen::VectorXd qpos(env->model()->nq), qvel(env->model()->nv);
  double env_seconds = 0.0, bare_seconds = 0.0;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    const int length = EnvEpisode(*env, seed, obs, zero);
    const Clock::time_point t1 = Clock::now();
    BareEpisode(*env, bare.get(), seed, length, qpos, qvel);
    const Clock::time_point t2 = Clock::now();
    benchmark::DoNotOptimize(bare->qpos[0]);
    env_seconds += Seconds(t0, t1);
    bare_seconds += Seconds(t1, t2);
    steps += length;
    ++seed;
    state.SetIterationTime(Seconds(t0, t1));
  }
  state.counters["env_steps_per_s"] = static_cast<double>(steps) / env_seconds;
  state.counters["bare_steps_per_s"] = static_cast<double>(steps) / bare_seconds;
  state.counters["ratio"] = bare_seconds / env_seconds;
  state.counters["us_per_step"] = 1e6 * env_seconds / static_cast<double>(steps);
  state.counters["episode_len"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}

void BM_LinearPolicy(benchmark::State& state, const std::string& name) {
  std::unique_ptr<MujocoEnv> env = MakeEnv(name);
  const int n_obs = env->observation_size(), n_act = env->action_size();
  Eigen::MatrixXd w(n_act, n_obs);
  sges::Rng rng(7, sges::RngDomain::kUser);
  for (int i = 0; i < w.size(); ++i) w.data()[i] = 0.01 * rng.Normal();
  Eigen::VectorXd obs(n_obs), action(n_act);
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    env->Reset(seed++, obs);
    for (int t = 0; t < env->max_episode_steps(); ++t) {
      action.noalias() = w * obs;
      ++steps;
      if (env->Step(action, obs).done) break;
    }
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["episode_len"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_PolicyVsBareStep(benchmark::State& state, const std::string& name) {
  std::unique_ptr<MujocoEnv> env = MakeEnv(name);
  sges::mujoco::DataPtr bare = sges::mujoco::MakeData(env->model());
  Eigen::VectorXd qpos(env->model()->nq), qvel(env->model()->nv);
  const int n_obs = env->observation_size(), n_act = env->action_size();
  const sges::rl::PolicyNetwork linear(n_obs, n_act), mlp(n_obs, n_act, {64, 64});
  const Eigen::VectorXd linear_theta = linear.InitialParameters(1), mlp_theta = mlp.InitialParameters(1);
  const sges::rl::FilterSnapshot filter = sges::rl::FilterSnapshot::Identity(n_obs);
  sges::rl::RolloutScratch scratch;
  double bare_seconds = 0.0, linear_seconds = 0.0, mlp_seconds = 0.0;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    sges::rl::RunningStat observed(n_obs);  // a training rollout's statistics, as the trainer keeps them
    const Clock::time_point start = Clock::now();
    const double t0 = ThreadCpuSeconds();
    const sges::rl::EpisodeResult a = sges::rl::RunEpisode(*env, linear, linear_theta, filter, seed,
                                                           env->max_episode_steps(), &observed, &scratch);
    const double t1 = ThreadCpuSeconds();
    const sges::rl::EpisodeResult b = sges::rl::RunEpisode(*env, mlp, mlp_theta, filter, seed,
                                                           env->max_episode_steps(), &observed, &scratch);
    const double t2 = ThreadCpuSeconds();
    BareEpisode(*env, bare.get(), seed, static_cast<int>(a.steps), qpos, qvel);
    const double t3 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(bare->qpos[0]);
    benchmark::DoNotOptimize(observed.count());
    if (a.steps != b.steps || a.total_return != b.total_return) {
      state.SkipWithError("the linear and MLP episodes differ: the MLP's initial action is not 0");
      return;
    }
    linear_seconds += t1 - t0;
    mlp_seconds += t2 - t1;
    bare_seconds += t3 - t2;
    steps += a.steps;
    ++seed;
    state.SetIterationTime(Seconds(start, Clock::now()));
  }
  const double n = static_cast<double>(steps);
  state.counters["bare_steps_per_s"] = n / bare_seconds;
  state.counters["linear_steps_per_s"] = n / linear_seconds;
  state.counters["mlp_steps_per_s"] = n / mlp_seconds;
  state.counters["linear_ratio"] = bare_seconds / linear_seconds;
  state.counters["mlp_ratio"] = bare_seconds / mlp_seconds;
  state.counters["mlp_us_over_linear"] = 1e6 * (mlp_seconds - linear_seconds) / n;
  state.counters["episode_len"] = n / static_cast<double>(state.iterations());
  state.counters["mlp_parameters"] = mlp.parameter_count();
}

void BM_PolicyAct(benchmark::State& state, const std::string& name, std::vector<int> hidden) {
  std::unique_ptr<MujocoEnv> env = MakeEnv(name);
  const sges::rl::PolicyNetwork net(env->observation_size(), env->action_size(), std::move(hidden));
  sges::Rng rng(7, sges::RngDomain::kUser);
  Eigen::VectorXd theta(net.parameter_count()), z(net.observation_size()), action(net.action_size());
  for (double& v : theta) v = 0.1 * rng.Normal();
  for (double& v : z) v = rng.Normal();
  sges::rl::PolicyScratch scratch;
  for (auto _ : state) {
    net.Act(theta, z, action, &scratch);
    benchmark::DoNotOptimize(action.data());
    benchmark::ClobberMemory();
  }
  state.counters["parameters"] = net.parameter_count();
}

// Runs `steps_per_thread` environment steps of zero-action episodes on each of `threads` threads.
// Returns the wall time; adds the threads' CPU time to *cpu_seconds.
double ParallelSeconds(const MujocoEnv& prototype, int threads, int steps_per_thread, std::uint64_t seed,
                       double* cpu_seconds) {
  std::vector<double> cpu(threads, 0.0);
  std::vector<std::unique_ptr<sges::rl::Environment>> envs;
  for (int t = 0; t < threads; ++t) envs.push_back(prototype.Clone());
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      const double cpu_start = ThreadCpuSeconds();
      auto& env = static_cast<MujocoEnv&>(*envs[t]);
      Eigen::VectorXd obs(env.observation_size());
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.action_size());
      std::uint64_t episode_seed = seed + 1000 * static_cast<std::uint64_t>(t);
      int done_steps = 0;
      while (done_steps < steps_per_thread) {
        env.Reset(episode_seed++, obs);
        for (int s = 0; s < env.max_episode_steps() && done_steps < steps_per_thread; ++s) {
          ++done_steps;
          if (env.Step(zero, obs).done) break;
        }
      }
      cpu[t] = ThreadCpuSeconds() - cpu_start;
    });
  }
  for (std::thread& worker : workers) worker.join();
  const double wall = Seconds(start, Clock::now());
  for (double c : cpu) *cpu_seconds += c;
  return wall;
}

void BM_TwoThreads(benchmark::State& state, const std::string& name, int steps_per_thread) {
  std::unique_ptr<MujocoEnv> env = MakeEnv(name);
  double one = 0.0, two = 0.0, cpu_one = 0.0, cpu_two = 0.0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    one += ParallelSeconds(*env, 1, steps_per_thread, seed, &cpu_one);
    two += ParallelSeconds(*env, 2, steps_per_thread, seed, &cpu_two);
    seed += 7;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["steps_per_s_1thread"] = steps_per_thread * iterations / one;
  state.counters["steps_per_s_2threads"] = 2.0 * steps_per_thread * iterations / two;
  state.counters["speedup"] = 2.0 * one / two;
  // CPU seconds per step on 1 thread over CPU seconds per step on 2 threads: 1 means the threads do
  // not slow each other down (no shared writes, no locks), whatever other processes do to wall time.
  state.counters["cpu_efficiency"] = cpu_one / (cpu_two / 2.0);
}

struct Task {
  const char* name;
  int parallel_steps;  // Per-thread workload of BM_TwoThreads (about 0.1-0.3 s on one core).
};

const Task kTasks[] = {{"HalfCheetah-v2", 4000}, {"Swimmer-v2", 4000}, {"Ant-v2", 800},
                       {"Humanoid-v2", 600},     {"Hopper-v2", 2000},  {"Walker2d-v2", 1500}};

int RegisterAll() {
  for (const Task& task : kTasks) {
    const std::string name = task.name;
    benchmark::RegisterBenchmark(("BM_EnvVsBareStep/" + name).c_str(), BM_EnvVsBareStep, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
    benchmark::RegisterBenchmark(("BM_LinearPolicy/" + name).c_str(), BM_LinearPolicy, name)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
    benchmark::RegisterBenchmark(("BM_PolicyVsBareStep/" + name).c_str(), BM_PolicyVsBareStep, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
    for (const auto& [shape, hidden] : std::vector<std::pair<std::string, std::vector<int>>>{
             {"linear", {}}, {"mlp64", {64}}, {"mlp64x64", {64, 64}}}) {
      benchmark::RegisterBenchmark(("BM_PolicyAct/" + name + "/" + shape).c_str(), BM_PolicyAct, name, hidden)
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.2);
    }
    benchmark::RegisterBenchmark(("BM_TwoThreads/" + name).c_str(), BM_TwoThreads, name, task.parallel_steps)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(1.0);
  }
  return 0;
}

const int kRegistered = RegisterAll();

}  // namespace

BENCHMARK_MAIN();
