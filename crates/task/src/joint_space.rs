//! The joint-space baseline (paper Fig. 22, SPEC §4): the same task and
//! observation as [`LocalNavEnv`], but the agent sets the 11 joint targets
//! directly at 50 Hz — no CPG — tracked by the same PIDs.

use slither_gait::Pid;
use slither_learn::{Env, Step};

use crate::TaskError;
use crate::config::LocalNavConfig;
use crate::env::{LocalNavEnv, LocalTask, ResetOptions};
use crate::robot::Controller;

/// Joint-space local navigation.
#[derive(Clone, Debug)]
pub struct JointSpaceEnv {
    /// The task (robot, goal, reward and episode bookkeeping) it shares with
    /// the CPG env.
    pub task: LocalNavEnv,
    pids: Vec<Pid>,
    /// Seconds each action is held (0.02: 50 Hz).
    pub control_s: f64,
}

impl JointSpaceEnv {
    /// The env for `cfg` (the same config as the CPG env).
    pub fn new(cfg: LocalNavConfig) -> Result<JointSpaceEnv, TaskError> {
        let task = LocalNavEnv::new(cfg)?;
        let n = task.robot.sim.model().n_joints();
        Ok(JointSpaceEnv { task, pids: vec![Pid::default(); n], control_s: 0.02 })
    }

    /// Joint target (rad) for an action entry in [-1, 1]: the joint range.
    pub fn target_rad(&self, action: f32) -> f64 {
        let limit = self.task.robot.sim.model().config.robot.joint_limit_rad;
        action.clamp(-1.0, 1.0) as f64 * limit
    }

    /// Decisions in a training episode (160 s at 50 Hz = 8000).
    pub fn episode_steps(&self) -> u64 {
        let c = self.task.config();
        (c.episode_decisions as f64 * c.decision_s / self.control_s).round() as u64
    }
}

/// The joints' PIDs tracking fixed targets: direct joint control.
struct JointControl<'a> {
    pids: &'a mut [Pid],
    pid: slither_gait::PidConfig,
    limit_nm: f64,
    targets: Vec<f64>,
}

impl Controller for JointControl<'_> {
    fn torques(&mut self, state: &slither_sim::State, dt_s: f64, torques: &mut Vec<f64>) {
        torques.clear();
        for (j, pid) in self.pids.iter_mut().enumerate() {
            torques.push(pid.torque(&self.pid, self.limit_nm, self.targets[j], 0.0, state.joint_pos[j], state.joint_vel[j], dt_s));
        }
    }

    fn targets(&self) -> &[f64] {
        &self.targets
    }
}

impl Env for JointSpaceEnv {
    fn obs_dim(&self) -> usize {
        self.task.config().observation.dim()
    }

    fn act_dim(&self) -> usize {
        self.pids.len()
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.reset_with(seed, ResetOptions::default())
    }

    fn step(&mut self, action: &[f32]) -> Step {
        assert_eq!(action.len(), self.pids.len(), "a joint-space action has one target per joint");
        let action = slither_gait::sanitize_action(action);
        let targets: Vec<f64> = action.iter().map(|&a| self.target_rad(a)).collect();
        // The episode's motors (domain randomisation may have drawn them).
        let limit_nm = self.task.robot.sim.model().config.robot.torque_limit_nm;
        let mut control = JointControl { pids: &mut self.pids, pid: self.task.config().gait.pid.clone(), limit_nm, targets };
        let mut reach = self.task.reach_test();
        let (reached, diverged) = match self.task.robot.run(self.control_s, self.control_s, &mut control, &mut reach) {
            Ok(r) => (r, false),
            Err(_) => (false, true),
        };
        let scale = self.control_s / self.task.config().decision_s;
        let steps = self.episode_steps();
        self.task.conclude(&action, reached, diverged, scale, steps)
    }
}

impl LocalTask for JointSpaceEnv {
    fn task(&self) -> &LocalNavEnv {
        &self.task
    }

    fn reset_with(&mut self, seed: u64, options: ResetOptions) -> Vec<f32> {
        self.pids.iter_mut().for_each(|p| *p = Pid::default());
        self.task.reset_with(seed, options)
    }
}
