//! Policies and training state as `safetensors` files.
//!
//! A policy file holds the actor's layers as PyTorch `nn.Linear` tensors
//! (`actor.{l}.weight` of shape out × in, `actor.{l}.bias`), the observation
//! statistics (`obs_mean`, `obs_std`) and, under the safetensors metadata key
//! `slither`, a JSON header: format version, sizes, output activation and
//! whatever the trainer adds (its config, seed). The same JSON is written
//! beside it as `<name>.json` for people to read; loading needs only the
//! `.safetensors` file, so a binary can embed one file.

use std::collections::HashMap;
use std::path::Path;

use safetensors::tensor::{Dtype, SafeTensors, TensorView};
use serde::{Deserialize, Serialize};

use crate::mlp::{Mlp, Output};
use crate::normalizer::Normalizer;

/// Version of the policy format this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// Why a checkpoint could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// File system trouble.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not a safetensors file, or one cut short.
    #[error("{0}: not a readable safetensors file ({1}); was it truncated or is it another format?")]
    Format(String, String),
    /// A safetensors file, but not a slither policy of this version and shape.
    #[error("{0}: {1}")]
    Content(String, String),
}

impl From<slither_io::WriteError> for CheckpointError {
    fn from(e: slither_io::WriteError) -> Self {
        CheckpointError::Io { path: e.path, source: e.source }
    }
}

/// The JSON header of a policy file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicyHeader {
    /// [`FORMAT_VERSION`] of the writer.
    pub format_version: u32,
    /// Layer widths, observation first.
    pub sizes: Vec<usize>,
    /// Output activation.
    pub output: Output,
    /// Whether observations are normalised by `obs_mean` / `obs_std`.
    pub normalize_obs: bool,
    /// Rows of `action_table` (0: the network's outputs are the action).
    #[serde(default)]
    pub action_table_rows: usize,
    /// Which kind of policy. Files written before this field have it
    /// derived from `action_table_rows` when read (see [`PolicyHeader::kind`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<PolicyKind>,
    /// Free-form provenance (training config, seed, algorithm…).
    #[serde(default)]
    pub extra: serde_json::Value,
}

/// What a policy's outputs are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PolicyKind {
    /// The network's outputs are the action.
    Continuous,
    /// The network scores the rows of an action table; the best row is the action.
    Discrete,
}

impl PolicyKind {
    /// The name in headers and provenance.
    pub fn name(self) -> &'static str {
        match self {
            PolicyKind::Continuous => "continuous",
            PolicyKind::Discrete => "discrete",
        }
    }
}

impl std::fmt::Display for PolicyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PolicyHeader {
    /// The policy's kind: the recorded one, or for files written before
    /// the field, the one its action table implies.
    pub fn kind(&self) -> PolicyKind {
        self.kind.unwrap_or(self.implied_kind())
    }

    fn implied_kind(&self) -> PolicyKind {
        if self.action_table_rows > 0 { PolicyKind::Discrete } else { PolicyKind::Continuous }
    }
}

impl PolicyHeader {
    /// A header from its JSON, checked: its kind (derived for files before
    /// the field), format version and layer sizes.
    fn parse(json: &str) -> Result<PolicyHeader, String> {
        let mut header: PolicyHeader = serde_json::from_str(json).map_err(|e| format!("bad slither header: {e}"))?;
        let implied = header.implied_kind();
        match header.kind {
            None => header.kind = Some(implied),
            Some(kind) if kind != implied => {
                return Err(format!("header says a {kind} policy but has {} action-table rows", header.action_table_rows));
            }
            Some(_) => {}
        }
        if header.format_version != FORMAT_VERSION {
            return Err(format!(
                "policy format version {} but this build reads version {FORMAT_VERSION}; retrain or use a matching slither",
                header.format_version
            ));
        }
        if header.sizes.len() < 2 || header.sizes.len() > 64 || header.sizes.iter().any(|&s| s == 0 || s > 65536) {
            return Err(format!("implausible layer sizes {:?}", header.sizes));
        }
        Ok(header)
    }
}

/// A loaded policy: normalise, then run the actor.
#[derive(Clone, Debug, PartialEq)]
pub struct Policy {
    /// The actor.
    pub actor: Mlp,
    /// Observation mean and std, applied when `header.normalize_obs`.
    pub obs_mean: Vec<f32>,
    /// See `obs_mean`.
    pub obs_std: Vec<f32>,
    /// A discrete action head: the network scores these actions and the
    /// highest-scoring row is the action.
    pub action_table: Option<Vec<Vec<f32>>>,
    /// The header it was saved with.
    pub header: PolicyHeader,
}

/// The row of a discrete head's action `table` that its `scores` select:
/// the highest-scoring one. The one decoder of a discrete head, for
/// policies and envs alike.
pub fn head_action<'a, R: AsRef<[f32]>>(table: &'a [R], scores: &[f32]) -> &'a [f32] {
    table[argmax(scores)].as_ref()
}

/// Index of the largest entry (the first of equals; 0 for an empty slice).
pub fn argmax(v: &[f32]) -> usize {
    let mut best = 0;
    for (k, &x) in v.iter().enumerate() {
        if x > v[best] {
            best = k;
        }
    }
    best
}

impl Policy {
    /// A policy from an actor and its observation statistics.
    pub fn new(actor: &Mlp, normalizer: &Normalizer, extra: serde_json::Value) -> Policy {
        Policy {
            obs_mean: normalizer.mean.iter().map(|&m| m as f32).collect(),
            obs_std: normalizer.std().iter().map(|&s| s as f32).collect(),
            header: PolicyHeader {
                format_version: FORMAT_VERSION,
                sizes: actor.sizes.clone(),
                output: actor.output,
                normalize_obs: normalizer.active(),
                action_table_rows: 0,
                kind: Some(PolicyKind::Continuous),
                extra,
            },
            action_table: None,
            actor: actor.clone(),
        }
    }

    /// With a discrete action head: the actor's outputs score `table`'s rows.
    pub fn with_action_table(mut self, table: Vec<Vec<f32>>) -> Policy {
        assert_eq!(table.len(), self.actor.output_dim(), "one table row per network output");
        self.header.action_table_rows = table.len();
        self.header.kind = Some(PolicyKind::Discrete);
        self.action_table = Some(table);
        self
    }

    /// Observation length.
    pub fn obs_dim(&self) -> usize {
        self.actor.input_dim()
    }

    /// Action length.
    pub fn act_dim(&self) -> usize {
        match &self.action_table {
            Some(t) => t.first().map(|r| r.len()).unwrap_or(0),
            None => self.actor.output_dim(),
        }
    }

    /// The network's raw outputs for one raw observation.
    pub fn outputs(&self, obs: &[f32]) -> Vec<f32> {
        let mut x = obs.to_vec();
        if self.header.normalize_obs {
            crate::normalizer::apply(&mut x, &self.obs_mean, &self.obs_std);
        }
        self.actor.predict(&x)
    }

    /// The action for one raw observation.
    pub fn act(&self, obs: &[f32]) -> Vec<f32> {
        let out = self.outputs(obs);
        match &self.action_table {
            Some(t) => head_action(t, &out).to_vec(),
            None => out,
        }
    }

    /// Serialises to safetensors bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut tensors: Vec<(String, Vec<usize>, Vec<f32>)> = Vec::new();
        let mut offset = 0;
        for (l, w) in self.actor.sizes.windows(2).enumerate() {
            let (n_in, n_out) = (w[0], w[1]);
            let weights = &self.actor.params[offset..offset + n_in * n_out];
            // Ours is in × out; PyTorch's Linear is out × in.
            let transposed: Vec<f32> = (0..n_out).flat_map(|o| (0..n_in).map(move |i| weights[i * n_out + o])).collect();
            tensors.push((format!("actor.{l}.weight"), vec![n_out, n_in], transposed));
            offset += n_in * n_out;
            tensors.push((format!("actor.{l}.bias"), vec![n_out], self.actor.params[offset..offset + n_out].to_vec()));
            offset += n_out;
        }
        tensors.push(("obs_mean".into(), vec![self.obs_dim()], self.obs_mean.clone()));
        tensors.push(("obs_std".into(), vec![self.obs_dim()], self.obs_std.clone()));
        if let Some(t) = &self.action_table {
            tensors.push(("action_table".into(), vec![t.len(), self.act_dim()], t.concat()));
        }
        let header = serde_json::to_string(&self.header).expect("header serialises");
        tensors_to_bytes(&tensors, HashMap::from([("slither".to_string(), header)]))
    }

    /// Parses safetensors bytes; `name` labels errors.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Policy, CheckpointError> {
        let (tensors, meta) = tensors_from_bytes(bytes, name)?;
        let content = |m: String| CheckpointError::Content(name.to_string(), m);
        let header_json = meta.get("slither").ok_or_else(|| content("no slither header: not a slither policy file".into()))?;
        let header = PolicyHeader::parse(header_json).map_err(content)?;
        // Every parameter must be in the file: no allocation beyond its size.
        let params: u64 = header.sizes.windows(2).map(|w| w[0] as u64 * w[1] as u64 + w[1] as u64).sum();
        if params > bytes.len() as u64 / 4 {
            return Err(content(format!("the header's layer sizes {:?} need {params} parameters, more than the file holds", header.sizes)));
        }
        let get = |key: &str, shape: &[usize]| -> Result<Vec<f32>, CheckpointError> {
            let (s, v) = tensors.get(key).ok_or_else(|| content(format!("tensor {key} is missing")))?;
            if s != shape {
                return Err(content(format!("tensor {key} has shape {s:?}, the header says {shape:?}")));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(content(format!("tensor {key} holds non-finite values")));
            }
            Ok(v.clone())
        };
        let mut params = Vec::with_capacity(Mlp::param_count(&header.sizes));
        for (l, w) in header.sizes.windows(2).enumerate() {
            let (n_in, n_out) = (w[0], w[1]);
            let t = get(&format!("actor.{l}.weight"), &[n_out, n_in])?;
            params.extend((0..n_in).flat_map(|i| (0..n_out).map(move |o| (i, o))).map(|(i, o)| t[o * n_in + i]));
            params.extend(get(&format!("actor.{l}.bias"), &[n_out])?);
        }
        let obs_dim = header.sizes[0];
        let obs_mean = get("obs_mean", &[obs_dim])?;
        let obs_std = get("obs_std", &[obs_dim])?;
        if obs_std.iter().any(|&s| s <= 0.0) {
            return Err(content("obs_std holds values ≤ 0".into()));
        }
        let actor = Mlp { sizes: header.sizes.clone(), output: header.output, params, layer_norm: false, late_input: None };
        let action_table = match header.action_table_rows {
            0 => None,
            rows if rows == actor.output_dim() => {
                let (shape, values) = tensors.get("action_table").ok_or_else(|| content("tensor action_table is missing".into()))?;
                if shape.len() != 2 || shape[0] != rows || shape[1] == 0 || values.iter().any(|v| !v.is_finite()) {
                    return Err(content(format!("tensor action_table has shape {shape:?}, expected [{rows}, n] of finite values")));
                }
                Some(values.chunks_exact(shape[1]).map(|r| r.to_vec()).collect())
            }
            rows => return Err(content(format!("{rows} action-table rows for {} network outputs", actor.output_dim()))),
        };
        Ok(Policy { actor, obs_mean, obs_std, action_table, header })
    }

    /// Writes `path` (atomically) and the readable `path` with `.json`.
    pub fn save(&self, path: &Path) -> Result<(), CheckpointError> {
        slither_io::write_atomic(path, &self.to_bytes())?;
        let json = serde_json::to_vec_pretty(&self.header).expect("header serialises");
        Ok(slither_io::write_atomic(&path.with_extension("json"), &json)?)
    }

    /// Reads a policy file.
    pub fn load(path: &Path) -> Result<Policy, CheckpointError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: name.clone(), source })?;
        Policy::from_bytes(&bytes, &name)
    }

    /// Checks the policy fits an env with these sizes.
    pub fn check_shape(&self, obs_dim: usize, act_dim: usize) -> Result<(), String> {
        if self.obs_dim() != obs_dim || self.act_dim() != act_dim {
            return Err(format!(
                "the policy maps {} observations to {} actions, this task needs {obs_dim} → {act_dim}",
                self.obs_dim(),
                self.act_dim()
            ));
        }
        Ok(())
    }
}

/// Named f32 tensors: (name, shape, values).
pub type Tensors = Vec<(String, Vec<usize>, Vec<f32>)>;

/// Serialises f32 tensors with string metadata.
pub fn tensors_to_bytes(tensors: &[(String, Vec<usize>, Vec<f32>)], meta: HashMap<String, String>) -> Vec<u8> {
    let raw: Vec<(String, Vec<usize>, Vec<u8>)> =
        tensors.iter().map(|(n, s, v)| (n.clone(), s.clone(), v.iter().flat_map(|x| x.to_le_bytes()).collect())).collect();
    let views: Vec<(String, TensorView)> = raw
        .iter()
        .map(|(n, s, b)| (n.clone(), TensorView::new(Dtype::F32, s.clone(), b).expect("shape matches data by construction")))
        .collect();
    safetensors::serialize(views, Some(meta)).expect("f32 tensors serialise")
}

/// Parses f32 tensors and metadata; any other dtype is an error.
#[allow(clippy::type_complexity)]
pub fn tensors_from_bytes(
    bytes: &[u8],
    name: &str,
) -> Result<(HashMap<String, (Vec<usize>, Vec<f32>)>, HashMap<String, String>), CheckpointError> {
    let st = SafeTensors::deserialize(bytes).map_err(|e| CheckpointError::Format(name.to_string(), e.to_string()))?;
    let (_, metadata) = SafeTensors::read_metadata(bytes).map_err(|e| CheckpointError::Format(name.to_string(), e.to_string()))?;
    let meta = metadata.metadata().clone().unwrap_or_default();
    let mut out = HashMap::new();
    for (tname, view) in st.tensors() {
        if view.dtype() != Dtype::F32 {
            return Err(CheckpointError::Content(name.to_string(), format!("tensor {tname} is {:?}, expected F32", view.dtype())));
        }
        let values = view.data().chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        out.insert(tname, (view.shape().to_vec(), values));
    }
    Ok((out, meta))
}
