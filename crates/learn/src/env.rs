//! The environment interface, with Gymnasium's semantics.

/// What one step returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Observation after the step.
    pub obs: Vec<f32>,
    /// Reward for the step.
    pub reward: f32,
    /// The episode ended in a terminal state: no value after it.
    pub terminated: bool,
    /// The episode was cut (time limit): the state still has a value.
    pub truncated: bool,
    /// Task-level successes during the step (e.g. goals reached), for metrics.
    pub successes: u32,
}

/// A reinforcement-learning environment with continuous actions in [-1, 1].
pub trait Env {
    /// Length of an observation.
    fn obs_dim(&self) -> usize;
    /// Length of an action.
    fn act_dim(&self) -> usize;
    /// Starts an episode, seeded, and returns the first observation.
    fn reset(&mut self, seed: u64) -> Vec<f32>;
    /// Applies `action` (entries in [-1, 1]) for one decision.
    fn step(&mut self, action: &[f32]) -> Step;
}

/// Something that can label an env's current state with a good action
/// (a teacher for behaviour cloning and DAgger; it may look at privileged
/// state the observation does not show).
pub trait Teacher<E: Env> {
    /// The teacher's action for `env`'s current state. `student` is what the
    /// student would do there: a teacher with several equally good answers
    /// should return the one nearest to it, so labels do not jump between
    /// modes that a regression would average into a bad action.
    fn label(&self, env: &E, student: &[f32]) -> Vec<f32>;
}
