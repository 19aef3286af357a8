//! What the picking nodes share: the port types of workcell values, the tree's `Workcell`
//! resource, the model being packed, the held object's offset under the cup, and the counters.

use std::path::Path;
use tightpack_bt::{Input, NodeError, PortType, TickContext};

use tightpack_workcell::asset::read_asset;
use tightpack_workcell::hardware::{PackingCounters, Workcell};
use tightpack_workcell::robot::RobotModel;
use tightpack_workcell::{CuboidModel, ObjectEstimate, PickPoint, Pose};

/// `Pose`: a rigid transform (`base_from_object`, `object_from_tool`).
pub fn pose_type() -> PortType {
    PortType::opaque::<Pose>("Pose")
}

/// `ObjectEstimate`: one sensed object.
pub fn object_type() -> PortType {
    PortType::opaque::<ObjectEstimate>("ObjectEstimate")
}

/// `PickPoint`: where the cup goes.
pub fn pick_point_type() -> PortType {
    PortType::opaque::<PickPoint>("PickPoint")
}

/// The robot model of the scene's URDF (see [`load_robot_model`]).
pub fn robot_model(workcell: &Workcell) -> Result<RobotModel, NodeError> {
    load_robot_model(&workcell.scene.robot.urdf)
}

/// The robot model of the URDF at `path`: the file, or for an `assets/…` path that does not
/// exist (the embedded default scene run outside the repository) the compiled-in copy.
pub fn load_robot_model(path: &Path) -> Result<RobotModel, NodeError> {
    let text = read_asset(path).map_err(|e| NodeError::new(format!("the robot model: {e}")))?;
    RobotModel::from_urdf_str(&text.text)
        .map_err(|e| NodeError::new(format!("the robot model ({}): {e}", text.path.display())))
}

/// The tree's workcell.
pub fn workcell<'a>(ctx: &TickContext<'a>) -> Result<&'a Workcell, NodeError> {
    ctx.resource::<Workcell>()
}

/// The optional input's value, `None` when the tree left it unset.
pub fn optional<T: Clone + Send + Sync + 'static>(
    ctx: &TickContext<'_>,
    input: &Input<T>,
) -> Result<Option<T>, NodeError> {
    if input.is_set() {
        input.get(ctx).map(Some)
    } else {
        Ok(None)
    }
}

/// The model named `name`, or the one of the scene's first target.
pub fn model(workcell: &Workcell, name: Option<String>) -> Result<CuboidModel, NodeError> {
    let scene = &workcell.scene;
    let name = match name {
        Some(n) => n,
        None => scene
            .targets
            .first()
            .map(|t| t.model.clone())
            .ok_or_else(|| NodeError::new("the scene has no target; set the `model` port"))?,
    };
    scene
        .model(&name)
        .cloned()
        .ok_or_else(|| NodeError::new(format!("the scene has no object model `{name}`")))
}

/// The current tool pose.
pub fn tool_pose(workcell: &Workcell) -> Result<Pose, NodeError> {
    Ok(workcell
        .arm
        .lock()
        .map_err(|_| NodeError::new("the arm is unusable: a thread panicked while holding it"))?
        .tool_pose())
}

/// The arm's joint positions now, radians.
pub fn arm_joints(workcell: &Workcell) -> Result<Vec<f64>, NodeError> {
    Ok(workcell
        .arm
        .lock()
        .map_err(|_| NodeError::new("the arm is unusable: a thread panicked while holding it"))?
        .joint_positions())
}

/// The held object's offset from the tool: from its estimate on the cup (`held`, the post-pick
/// check) when given, else the `object_from_tool` the pick wrote.
pub fn held_offset(
    workcell: &Workcell,
    held: Option<ObjectEstimate>,
    object_from_tool: Option<Pose>,
) -> Result<Pose, NodeError> {
    match (held, object_from_tool) {
        (Some(h), _) => Ok(h.base_from_object.inverse() * tool_pose(workcell)?),
        (None, Some(p)) => Ok(p),
        (None, None) => Err(NodeError::new(
            "set `held_object` (the post-pick estimate) or `object_from_tool` (from Pick)",
        )),
    }
}

/// Applies `change` to the workcell's counters.
pub fn count(workcell: &Workcell, change: impl FnOnce(&mut PackingCounters)) {
    if let Ok(mut counters) = workcell.counters.lock() {
        change(&mut counters);
    }
}

/// The yaw of the tool's x axis of `pose` about world z.
pub fn yaw_of(pose: &Pose) -> f64 {
    let x = pose.rotation * tightpack_workcell::nalgebra::Vector3::x();
    x.y.atan2(x.x)
}

/// The tool yaw that lines the cup up with the object's longest horizontal edge.
pub fn object_yaw(model: &CuboidModel, base_from_object: &Pose) -> f64 {
    use tightpack_workcell::nalgebra::Vector3;
    let mut best = (f64::NEG_INFINITY, 0.0);
    for i in 0..3 {
        let mut e = Vector3::zeros();
        e[i] = 1.0;
        let axis = base_from_object.rotation * e;
        let horizontal = (axis.x * axis.x + axis.y * axis.y).sqrt();
        if horizontal > 0.7 && model.size[i] > best.0 {
            best = (model.size[i], axis.y.atan2(axis.x));
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The regression behind `tightpack run trees/v1_full.yaml` failing outside the repository
    /// (`cannot read URDF file assets/robots/iiwa14.urdf`): the embedded default scene names
    /// its URDF by the repository path, which the nodes read as a file relative to the working
    /// directory. Tests run in the crate's directory, where that path does not exist.
    #[test]
    fn the_embedded_urdf_is_found_outside_the_repository() {
        let path = Path::new("assets/robots/iiwa14.urdf");
        assert!(!path.exists());
        let robot = load_robot_model(path).expect("the compiled-in URDF");
        assert_eq!(robot.dof(), 7);
        assert!(load_robot_model(Path::new("no/such/robot.urdf")).is_err());
    }
}
