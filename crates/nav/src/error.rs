//! What can go wrong in navigation, as one error type whose message tells
//! the user what to change.

/// An error of the navigation layer.
#[derive(Debug, thiserror::Error)]
pub enum NavError {
    /// Bad input — a setting, a file's key, a flag that contradicts a
    /// file, a world that cannot host a run; the message names it.
    #[error("{0}")]
    Input(String),
    /// The planner refused its input or its config.
    #[error(transparent)]
    Plan(#[from] slither_plan::PlanError),
    /// The simulator refused its config or diverged.
    #[error(transparent)]
    Sim(#[from] slither_sim::SimError),
    /// The task refused its config.
    #[error(transparent)]
    Task(#[from] slither_task::TaskError),
    /// A policy file could not be read or is not a policy.
    #[error(transparent)]
    Policy(#[from] slither_learn::checkpoint::CheckpointError),
    /// A learner config was refused (benchmarks).
    #[error(transparent)]
    Agent(#[from] slither_learn::AgentConfigError),
    /// A recording could not be written (a full disk, a folder gone).
    #[error(transparent)]
    Record(#[from] slither_io::recording::RecordingError),
    /// A file could not be read.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// Why (said in the message, so not also a `source` that error
        /// chains would print a second time).
        cause: std::io::Error,
    },
}

/// A file that could not be written is named with its cause once.
impl From<slither_io::WriteError> for NavError {
    fn from(e: slither_io::WriteError) -> Self {
        NavError::Io { path: e.path, cause: e.source }
    }
}

/// The navigation layer's result.
pub type Result<T, E = NavError> = std::result::Result<T, E>;

/// A [`NavError::Input`] from a format string.
macro_rules! input {
    ($($arg:tt)*) => {
        $crate::error::NavError::Input(format!($($arg)*))
    };
}
pub(crate) use input;
