//! `--snapshots DIR`'s action labels: beside the frames, one line of `actions.jsonl` per
//! primitive the tree executed, so that a learned perception or policy can be trained on an
//! episode (which action, with which parameters, what it did to the objects).
//!
//! A *primitive* here is a leaf action node of a plugin (not an engine built-in) that ran over
//! at least one tick (it returned Running): picks, transfers, topples, pushes, corrections and
//! arm moves. Sensing nodes that answer within their tick and conditions are not actions.
//! Each line, written when the action ends (so a killed run keeps the finished ones):
//!
//! ```json
//! {"action": 3, "primitive": "AdaptivePush", "node": "V1/…/AdaptivePush[1]",
//!  "status": "SUCCESS", "start_tick": 812, "end_tick": 1010, "start_t": 8.12, "end_t": 10.1,
//!  "frames": [14, 14],
//!  "ports": {"target": {"written": "{target_pose}", "value": {"position": [..], "quaternion": [..]}}, …},
//!  "before": {"tool": {…}, "held": null, "objects": [{"index": 0, "model": "soap", "position": [..], "quaternion": [..]}, …]},
//!  "after": {…}}
//! ```
//!
//! `status` is how it ended (`SUCCESS`, `FAILURE`, or `HALTED` when its parent stopped it);
//! `frames` the snapshot numbers taken before it started and by its end (the `NNNN` of the
//! PNG files: the frame the action was decided on is the first, the frames it took itself
//! follow); `ports` every attribute of the node as written and, for an entry (`{key}`), its
//! value when the action started (numbers, strings, booleans, poses; other types by name)
//! and, where the action changed it (its outputs), `value_after`;
//! poses are base-frame metres and quaternions `[x, y, z, w]`. `before`/`after` are the
//! simulator's true poses (absent on a real workcell, which has no ground truth).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde_json::{Value as Json, json};
use tightpack_bt::{
    NodeKind, Observer, PortSource, Registry, ScopeId, Status, StatusChange, Tree, Value,
};
use tightpack_workcell::hardware::Workcell;
use tightpack_workcell::{ObjectEstimate, Pose};

use super::EpisodeError;

/// The labels file in the snapshot directory.
pub const ACTIONS_FILE: &str = "actions.jsonl";

/// What a primitive node's ports are, read once from the tree.
struct PrimitiveNode {
    type_name: String,
    scope: ScopeId,
    /// Every attribute as written: key, text, the entry it names (if any).
    attributes: Vec<(String, String, Option<String>)>,
}

/// An action that has ended, its line written after the tick (when its outputs are read).
struct EndedAction {
    node: u32,
    path: String,
    open: OpenAction,
    end_tick: u64,
    end_t: f64,
    status: &'static str,
    after: Json,
}

/// An action that has started and not ended.
struct OpenAction {
    start_tick: u64,
    start_t: f64,
    first_frame: u32,
    ports: Json,
    before: Json,
}

/// Writes `actions.jsonl`; see the module docs.
pub struct ActionLabels {
    workcell: Workcell,
    frames: Arc<Mutex<u32>>,
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// The primitive nodes, by node index (`None`: not a primitive).
    primitives: Vec<Option<PrimitiveNode>>,
    open: BTreeMap<u32, OpenAction>,
    /// Nodes that went Running this tick, their ports to read after it.
    started: Vec<u32>,
    /// Actions that ended this tick, written after it.
    ended: Vec<EndedAction>,
    count: u64,
    first_error: Option<String>,
}

impl ActionLabels {
    /// Labels the primitives of `tree` run on `workcell`, into `dir/actions.jsonl`; `frames`
    /// counts the snapshots taken so far.
    pub fn start(
        dir: &Path,
        tree: &Tree,
        workcell: &Workcell,
        frames: Arc<Mutex<u32>>,
    ) -> Result<ActionLabels, EpisodeError> {
        let path = dir.join(ACTIONS_FILE);
        let file = std::fs::File::create(&path).map_err(|e| EpisodeError::Write {
            path: path.clone(),
            message: e.to_string(),
        })?;
        Ok(ActionLabels {
            workcell: workcell.clone(),
            frames,
            path,
            file: std::io::BufWriter::new(file),
            primitives: primitive_nodes(tree),
            open: BTreeMap::new(),
            started: Vec::new(),
            ended: Vec::new(),
            count: 0,
            first_error: None,
        })
    }

    /// How many actions were labelled.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Writes what is still pending and flushes the file; the number of actions labelled,
    /// or the first write error.
    pub fn finish(mut self) -> Result<u64, EpisodeError> {
        for ended in std::mem::take(&mut self.ended) {
            self.write(ended, None);
        }
        if let Err(e) = self.file.flush() {
            self.first_error.get_or_insert(e.to_string());
        }
        match self.first_error {
            Some(message) => Err(EpisodeError::Write {
                path: self.path,
                message,
            }),
            None => Ok(self.count),
        }
    }

    fn frames_taken(&self) -> u32 {
        self.frames.lock().map_or(0, |n| *n)
    }

    /// The tool pose, the held object and the true objects (the latter two only with ground
    /// truth).
    fn world_state(&self) -> Json {
        let tool = self.workcell.tool_pose().ok().map(|p| pose_json(&p));
        let mut state = json!({ "tool": tool });
        if let Some(truth) = &self.workcell.ground_truth
            && let Ok(truth) = truth.lock()
        {
            let objects: Vec<Json> = truth
                .objects()
                .iter()
                .map(|o| {
                    let mut j = pose_json(&o.base_from_object);
                    j["index"] = json!(o.index);
                    j["model"] = json!(o.model);
                    j
                })
                .collect();
            state["held"] = json!(truth.held_object());
            state["objects"] = Json::Array(objects);
        }
        state
    }

    /// Writes the line of `ended`; with the tree, each entry port whose value the action
    /// changed gets `value_after`.
    fn write(&mut self, mut ended: EndedAction, tree: Option<&Tree>) {
        let Some(Some(primitive)) = self.primitives.get(ended.node as usize) else {
            return;
        };
        if let Some(tree) = tree
            && let Json::Object(ports) = &mut ended.open.ports
        {
            let now = port_values(tree, primitive);
            for (key, port) in ports.iter_mut() {
                let after = now.get(key).and_then(|p| p.get("value"));
                if let Some(after) = after
                    && port.get("value") != Some(after)
                {
                    port["value_after"] = after.clone();
                }
            }
        }
        self.count += 1;
        let open = ended.open;
        let line = json!({
            "action": self.count,
            "primitive": primitive.type_name,
            "node": ended.path,
            "status": ended.status,
            "start_tick": open.start_tick,
            "end_tick": ended.end_tick,
            "start_t": open.start_t,
            "end_t": ended.end_t,
            "frames": [open.first_frame, self.frames_taken()],
            "ports": open.ports,
            "before": open.before,
            "after": ended.after,
        });
        if let Err(e) = writeln!(self.file, "{line}").and_then(|()| self.file.flush()) {
            self.first_error.get_or_insert(e.to_string());
        }
    }
}

impl Observer for ActionLabels {
    fn status_changed(&mut self, change: &StatusChange<'_>) {
        let is_primitive = matches!(self.primitives.get(change.node as usize), Some(Some(_)));
        if !is_primitive {
            return;
        }
        let t = change.time.as_secs_f64();
        match (change.from, change.to) {
            (from, Status::Running) if from != Status::Running => {
                let open = OpenAction {
                    start_tick: change.tick,
                    start_t: t,
                    first_frame: self.frames_taken(),
                    ports: Json::Null,
                    before: self.world_state(),
                };
                self.open.insert(change.node, open);
                self.started.push(change.node);
            }
            (Status::Running, to) => {
                if let Some(open) = self.open.remove(&change.node) {
                    let status = match to {
                        Status::Success => "SUCCESS",
                        Status::Failure => "FAILURE",
                        _ => "HALTED",
                    };
                    let after = self.world_state();
                    self.ended.push(EndedAction {
                        node: change.node,
                        path: change.path.to_string(),
                        open,
                        end_tick: change.tick,
                        end_t: t,
                        status,
                        after,
                    });
                }
            }
            _ => {}
        }
    }

    fn tick_done(&mut self, tree: &Tree, _tick: u64, _now: std::time::Duration) {
        // The ports of the actions that started in this tick, as the tick left the entries:
        // the values the action was started with (it reads them on its first tick).
        for node in std::mem::take(&mut self.started) {
            let Some(Some(primitive)) = self.primitives.get(node as usize) else {
                continue;
            };
            let ports = port_values(tree, primitive);
            if let Some(open) = self.open.get_mut(&node) {
                open.ports = ports;
            }
        }
        for ended in std::mem::take(&mut self.ended) {
            self.write(ended, Some(tree));
        }
    }
}

/// The primitives of `tree` by node index: plugin leaf actions (see the module docs).
fn primitive_nodes(tree: &Tree) -> Vec<Option<PrimitiveNode>> {
    let builtins = Registry::with_builtins();
    let (Some(asts), Some(definitions)) = (tree.node_asts(), tree.definitions()) else {
        return Vec::new();
    };
    asts.iter()
        .zip(tree.node_infos())
        .map(|(ast, info)| {
            let action = definitions
                .model(&ast.type_name)
                .is_some_and(|m| m.kind == NodeKind::Action);
            let builtin = builtins.model(&ast.type_name).is_some();
            (action && !builtin && ast.children.is_empty()).then(|| PrimitiveNode {
                type_name: ast.type_name.to_string(),
                scope: info.scope,
                attributes: ast
                    .attributes
                    .iter()
                    .map(|a| match &a.value {
                        PortSource::Literal(text) => (a.key.to_string(), text.clone(), None),
                        PortSource::Entry(key) => {
                            (a.key.to_string(), format!("{{{key}}}"), Some(key.clone()))
                        }
                    })
                    .collect(),
            })
        })
        .collect()
}

/// Every attribute of `primitive` as written, with an entry's value now.
fn port_values(tree: &Tree, primitive: &PrimitiveNode) -> Json {
    let blackboard = tree.blackboard();
    let mut ports = serde_json::Map::new();
    for (key, written, entry) in &primitive.attributes {
        let mut port = json!({ "written": written });
        if let Some(entry) = entry
            && let Some(slot) = blackboard.find_present(primitive.scope, entry)
            && !matches!(blackboard.value(slot), Value::Empty)
        {
            port["value"] = value_json(blackboard.value(slot));
        }
        ports.insert(key.clone(), port);
    }
    Json::Object(ports)
}

/// A blackboard value as JSON: scalars as themselves, poses and object estimates as poses,
/// anything else by its type name.
fn value_json(value: &Value) -> Json {
    if let Some(j) = value.to_json() {
        return j;
    }
    if let Some(pose) = value.borrow::<Pose>() {
        return pose_json(pose);
    }
    if let Some(estimate) = value.borrow::<ObjectEstimate>() {
        let mut j = pose_json(&estimate.base_from_object);
        j["type"] = json!("ObjectEstimate");
        return j;
    }
    json!({ "type": value.type_name() })
}

fn pose_json(pose: &Pose) -> Json {
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    json!({ "position": [t.x, t.y, t.z], "quaternion": [q.x, q.y, q.z, q.w] })
}
