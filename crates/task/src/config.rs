//! The local-navigation task's settings (SPEC §4): robot, gait, frame,
//! decision period, goals, reward and the optional arena.

use serde::{Deserialize, Serialize};
use slither_gait::GaitConfig;
use slither_sim::{SimConfig, WallBox};

use crate::env::ObservationLayout;
use crate::maze::MazeEpisodes;
use crate::randomize::DomainRandomization;
use crate::realism::Realism;
use crate::reward::RewardWeights;
use crate::robot::FrameKind;

/// The local-navigation task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LocalNavConfig {
    /// Physics.
    pub sim: SimConfig,
    /// Gait layer.
    pub gait: GaitConfig,
    /// Observation frame.
    pub frame: FrameKind,
    /// What the policy observes. Left out of written configs when it is
    /// the paper's, so the headers of paper-21 policies read as they did
    /// (a header without it observes the paper's 21).
    #[serde(skip_serializing_if = "ObservationLayout::is_paper")]
    pub observation: ObservationLayout,
    /// How long an action is held, s.
    pub decision_s: f64,
    /// Decisions per training episode (80 × 2 s = 160 s); the end is a truncation.
    pub episode_decisions: u32,
    /// Side of the square, centred on the robot, goals spawn in, m.
    pub goal_square_m: f64,
    /// A goal within this distance of the frame origin is reached, m.
    pub reach_m: f64,
    /// Reward weights.
    pub reward: RewardWeights,
    /// Time lying still before an episode, s.
    pub settle_s: f64,
    /// Displacements are multiplied by this in the observation, 1/m.
    pub displacement_scale: f64,
    /// Domain randomisation of training episodes (off by default).
    pub randomize: DomainRandomization,
    /// A closed square arena around the task (off by default: SPEC §4's
    /// task is open ground). Left out of written configs when off, so the
    /// policy headers of open-ground runs are as they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walls: Option<ArenaWalls>,
    /// Episodes in whole mazes instead of open ground (off by default, and
    /// then left out of written configs): see [`MazeEpisodes`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maze: Option<MazeEpisodes>,
    /// Sensing and actuation errors (SPEC §10; ideal by default, and then
    /// left out of written configs, so headers read as they did).
    #[serde(skip_serializing_if = "Realism::is_ideal")]
    pub realism: Realism,
}

/// Walls around the local task: a square arena of `side_m` inside, centred
/// on the middle of the body as built, with the mazes' wall contact and
/// their `over_wall` rule (a body on top of a wall ends the episode).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArenaWalls {
    /// Wall height, m (SPEC §5's maze walls: 1.0).
    pub height_m: f64,
    /// Inner side of the arena, m (the goal square, 8 m, fits inside).
    pub side_m: f64,
    /// Wall thickness, m.
    pub thickness_m: f64,
    /// Goals spawn at least this far from the walls, m.
    pub goal_clearance_m: f64,
}

impl Default for ArenaWalls {
    fn default() -> Self {
        ArenaWalls { height_m: 1.0, side_m: 10.0, thickness_m: 0.1, goal_clearance_m: 0.5 }
    }
}

impl ArenaWalls {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("height_m", self.height_m), ("side_m", self.side_m), ("thickness_m", self.thickness_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("env.walls.{name} must be a finite number > 0, got {v}"));
            }
        }
        let c = self.goal_clearance_m;
        if !(c.is_finite() && c >= 0.0 && 2.0 * c < self.side_m) {
            return Err(format!("env.walls.goal_clearance_m must be ≥ 0 and under half of side_m ({}), got {c}", self.side_m));
        }
        Ok(())
    }

    /// The four wall boxes around `centre` (x, y), m.
    pub fn boxes(&self, centre: [f64; 2]) -> Vec<WallBox> {
        let (h, t) = (0.5 * self.side_m, self.thickness_m);
        let [cx, cy] = centre;
        let wall = |min: [f64; 2], max: [f64; 2]| WallBox::block(min, max, self.height_m);
        vec![
            wall([cx - h - t, cy - h - t], [cx + h + t, cy - h]),
            wall([cx - h - t, cy + h], [cx + h + t, cy + h + t]),
            wall([cx - h - t, cy - h], [cx - h, cy + h]),
            wall([cx + h, cy - h], [cx + h + t, cy + h]),
        ]
    }

    /// Whether a goal at (x, y) keeps its clearance inside the arena around `centre`.
    pub(crate) fn clear(&self, centre: [f64; 2], x: f64, y: f64) -> bool {
        let half = 0.5 * self.side_m - self.goal_clearance_m;
        (x - centre[0]).abs() <= half && (y - centre[1]).abs() <= half
    }
}

impl Default for LocalNavConfig {
    fn default() -> Self {
        LocalNavConfig {
            sim: SimConfig::default(),
            gait: GaitConfig::default(),
            frame: FrameKind::Robot,
            observation: ObservationLayout::Paper21,
            decision_s: 2.0,
            episode_decisions: 80,
            goal_square_m: 8.0,
            reach_m: 0.4,
            reward: RewardWeights::default(),
            settle_s: 0.5,
            displacement_scale: 0.25,
            randomize: DomainRandomization::default(),
            walls: None,
            maze: None,
            realism: Realism::default(),
        }
    }
}

impl LocalNavConfig {
    /// The config checked, without what only older files carry (the PID's
    /// copy of the motor limit, once checked against the robot's).
    pub fn validated(mut self) -> Result<LocalNavConfig, String> {
        self.validate()?;
        self.gait.pid.legacy_torque_limit_nm = None;
        Ok(self)
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        self.sim.validate().map_err(|e| e.to_string())?;
        self.gait.validate().map_err(|e| e.to_string())?;
        if let Some(old) = self.gait.pid.legacy_torque_limit_nm
            && old != self.sim.robot.torque_limit_nm
        {
            return Err(format!(
                "env.gait.pid.torque_limit_nm ({old}) differs from env.sim.robot.torque_limit_nm ({}): the motor limit is the robot's; drop the first",
                self.sim.robot.torque_limit_nm
            ));
        }
        let positive = [
            ("decision_s", self.decision_s),
            ("goal_square_m", self.goal_square_m),
            ("reach_m", self.reach_m),
            ("displacement_scale", self.displacement_scale),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("env.{name} must be a finite number > 0, got {v}"));
            }
        }
        let r = &self.reward;
        for (name, v) in [
            ("settle_s", self.settle_s),
            ("reward.proximity", r.proximity),
            ("reward.progress", r.progress),
            ("reward.smoothness", r.smoothness),
            ("reward.reach_bonus", r.reach_bonus),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("env.{name} must be a finite number ≥ 0, got {v}"));
            }
        }
        if self.episode_decisions == 0 {
            return Err("env.episode_decisions must be ≥ 1".into());
        }
        if let Some(w) = &self.walls {
            w.validate()?;
        }
        if let Some(m) = &self.maze {
            if self.walls.is_some() {
                return Err("env.walls and env.maze exclude each other: a maze episode has its own walls".into());
            }
            let body = &self.sim.robot;
            m.validate(body.n_links as f64 * body.link_length_m + 2.0 * body.link_radius_m)?;
        }
        self.realism.validate(self.decision_s)?;
        if let Some([_, most]) = self.randomize.latency_ms
            && most >= self.decision_s * 1e3
        {
            return Err(format!(
                "env.randomize.latency_ms must stay below the {} ms decision period, got up to {most}",
                self.decision_s * 1e3
            ));
        }
        self.randomize.validate()
    }
}
