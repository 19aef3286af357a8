//! What the pushing nodes share: port types, the tree's `Workcell`, the model and bin being
//! packed, the held object's offset, the target bin's cloud, and the failure reasons.

use tightpack_bt::{Input, NodeError, Output, PortType, Status, TickContext};
use tightpack_workcell::hardware::{PackingCounters, Workcell};
use tightpack_workcell::motion_sequence::{FailureKind, MotionSequence};
use tightpack_workcell::nalgebra::{Point3, Vector3};
use tightpack_workcell::scene::Bin;
use tightpack_workcell::{CuboidModel, ObjectEstimate, PointCloud, Pose};

use crate::PushError;

/// `Pose`: a rigid transform.
pub fn pose_type() -> PortType {
    PortType::opaque::<Pose>("Pose")
}

/// `ObjectEstimate`: one sensed object.
pub fn object_type() -> PortType {
    PortType::opaque::<ObjectEstimate>("ObjectEstimate")
}

/// `PointCloud`: points in the base frame.
pub fn cloud_type() -> PortType {
    PortType::opaque::<PointCloud>("PointCloud")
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

/// The model and the target bin: those named, or the scene's first target's.
pub fn model_and_bin(
    workcell: &Workcell,
    model: Option<String>,
    bin: Option<String>,
) -> Result<(CuboidModel, Bin), NodeError> {
    let scene = &workcell.scene;
    let first = scene.targets.first();
    let model_name = model
        .or_else(|| first.map(|t| t.model.clone()))
        .ok_or_else(|| NodeError::new("the scene has no target; set the `model` port"))?;
    let bin_name = bin
        .or_else(|| first.map(|t| t.bin.clone()))
        .ok_or_else(|| NodeError::new("the scene has no target; set the `bin` port"))?;
    let model = scene
        .model(&model_name)
        .cloned()
        .ok_or_else(|| NodeError::new(format!("the scene has no object model `{model_name}`")))?;
    let bin = scene
        .bin(&bin_name)
        .cloned()
        .ok_or_else(|| NodeError::new(format!("the scene has no bin `{bin_name}`")))?;
    Ok((model, bin))
}

/// The current tool pose.
pub fn tool_pose(workcell: &Workcell) -> Result<Pose, NodeError> {
    Ok(workcell
        .arm
        .lock()
        .map_err(|_| NodeError::new("the arm is unusable: a thread panicked while holding it"))?
        .tool_pose())
}

/// The held object's offset from the tool, from its estimate on the cup or from Pick.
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

/// Among the box's symmetric equivalents of `target`, the one the held object reaches with
/// the least wrist turn from `tool` while the cup keeps pointing as it does.
pub fn equivalent_target(
    model: &CuboidModel,
    target: &Pose,
    object_from_tool: &Pose,
    tool: &Pose,
) -> Pose {
    let cup_now = tool.rotation * Vector3::z();
    let mut best = (f64::INFINITY, *target);
    for symmetry in model.symmetry_group() {
        let object = target * symmetry;
        let at = object * object_from_tool;
        let cost = 10.0 * (at.rotation * Vector3::z() - cup_now).norm()
            + at.rotation.angle_to(&tool.rotation);
        if cost < best.0 - 1e-12 {
            best = (cost, object);
        }
    }
    best.1
}

/// The target bin's cloud: the `cloud` port when set, else a capture of the bin's camera;
/// only points inside the bin (grown by 1 cm) are kept.
pub fn bin_cloud(
    workcell: &Workcell,
    bin: &Bin,
    cloud: Option<PointCloud>,
    camera: Option<String>,
) -> Result<Vec<Point3<f64>>, String> {
    let cloud = match cloud {
        Some(c) => c,
        None => {
            let name = match camera {
                Some(n) => n,
                None => workcell
                    .scene
                    .camera_for_bin(&bin.name)
                    .map(|c| c.name.clone())
                    .ok_or_else(|| {
                        format!(
                            "no camera looks into bin `{}`; set `camera` or `cloud`",
                            bin.name
                        )
                    })?,
            };
            let handle = workcell
                .cameras
                .get(&name)
                .ok_or_else(|| format!("no camera `{name}` in the workcell"))?;
            let frame = handle
                .lock()
                .map_err(|_| format!("camera `{name}` is unusable"))?
                .capture()
                .map_err(|e| e.to_string())?;
            frame.to_point_cloud().0
        }
    };
    Ok(cloud
        .points
        .into_iter()
        .filter(|p| bin.contains(p, 0.01))
        .collect())
}

/// The cloud without the held object (its box at `base_from_object`, grown by `margin`) and
/// without the column above it (the cup and the arm): a capture taken with the object over
/// the bin shows it, and the pre-push box's clear column would meet it.
pub fn without_held(
    points: Vec<Point3<f64>>,
    model: &CuboidModel,
    base_from_object: &Pose,
    margin: f64,
) -> Vec<Point3<f64>> {
    let corners = model.corners().map(|c| base_from_object * c);
    let (mut lo, mut hi) = (corners[0].coords, corners[0].coords);
    for c in &corners[1..] {
        lo = lo.inf(&c.coords);
        hi = hi.sup(&c.coords);
    }
    points
        .into_iter()
        .filter(|p| {
            let inside_column = p.x >= lo.x - margin
                && p.x <= hi.x + margin
                && p.y >= lo.y - margin
                && p.y <= hi.y + margin
                && p.z >= lo.z - margin;
            !inside_column
        })
        .collect()
}

/// Algorithm 2's obstacle set `X` for a push into `bin`: the `captured` cloud without the held
/// object's column (the object at `held` on the cup, see [`without_held`]), plus the bin's
/// inner wall faces from the scene ([`Bin::inner_wall_points`]): a capture with the arm over the bin
/// does not show the walls beside the target, and they are obstacles all the same. Where the
/// walls are, the scene's faces replace what the camera saw: the camera's points on a wall
/// face scatter a few millimetres into the bin (depth noise on a surface seen at a grazing
/// angle), which in a tight grid's few millimetres of room reads as an obstacle that is not
/// there.
pub fn push_obstacles(
    captured: Vec<Point3<f64>>,
    model: &CuboidModel,
    held: &Pose,
    bin: &Bin,
) -> Vec<Point3<f64>> {
    let bin_from_base = bin.base_from_bin.inverse();
    let half = bin.inner_size / 2.0;
    let off_the_walls = captured
        .into_iter()
        .filter(|p| {
            let q = bin_from_base * p;
            q.x.abs() < half.x - WALL_BAND && q.y.abs() < half.y - WALL_BAND
        })
        .collect();
    let mut obstacles = without_held(off_the_walls, model, held, 0.01);
    obstacles.extend(bin.inner_wall_points(WALL_POINT_SPACING));
    obstacles
}

/// Captured points closer than this to an inner wall face are the wall's (replaced by the
/// scene's faces), metres: about three times the SR300's depth noise at the bin.
const WALL_BAND: f64 = 0.004;

/// Grid of the sampled wall faces, metres: finer than the pre-push step `|u|` (5 mm) and the
/// smallest expansion the local-minimum check works with, so no box slips between two points.
const WALL_POINT_SPACING: f64 = 0.002;

/// The `reason` name of a push that could not be planned.
pub fn push_reason(error: &PushError) -> &'static str {
    match error {
        PushError::MaxIterations { .. } => "max_iterations",
        PushError::NoRoom { .. } => "no_room",
        PushError::NoClearance { .. } => "no_clearance",
        PushError::PushTooLong { .. } => "push_too_long",
        PushError::WallTooStiff { .. } => "wall_too_stiff",
        PushError::InvalidParameter(_) => "invalid_parameter",
    }
}

/// Writes `reason` and `detail` and returns Failure.
pub fn fail(
    ctx: &mut TickContext<'_>,
    reason: &Output<String>,
    detail: &Output<String>,
    kind: &str,
    message: impl ToString,
) -> Result<Status, NodeError> {
    let message = message.to_string();
    ctx.explain_failure(kind, &message);
    reason.set(ctx, kind.to_string())?;
    detail.set(ctx, message)?;
    Ok(Status::Failure)
}

/// Applies `change` to the workcell's counters.
pub fn count(workcell: &Workcell, change: impl FnOnce(&mut PackingCounters)) {
    if let Ok(mut counters) = workcell.counters.lock() {
        change(&mut counters);
    }
}

/// Polls a push node's motion: a success is a transfer (the object is let go in the target
/// bin), a failure named `collision` a push whose object met something on the way down.
pub fn tick_push(
    sequence: Option<&mut MotionSequence>,
    ctx: &mut TickContext<'_>,
    reason: &Output<String>,
    detail: &Output<String>,
) -> Result<Status, NodeError> {
    let Some(sequence) = sequence else {
        return Ok(Status::Failure);
    };
    let status = sequence.tick(ctx, reason, detail)?;
    match status {
        Status::Success => count(workcell(ctx)?, |c| c.transfers += 1),
        Status::Failure if sequence.failure() == Some(FailureKind::Collision) => {
            count(workcell(ctx)?, |c| c.push_collisions += 1)
        }
        _ => {}
    }
    Ok(status)
}

/// What every push node starts from: the model and bin being packed, the held object's offset
/// under the cup, the tool pose, and the target turned to the box symmetry nearest the held
/// object's orientation.
pub struct HeldPlacement {
    /// The object model.
    pub model: CuboidModel,
    /// The target bin.
    pub bin: Bin,
    /// `object_from_tool`: the held object's offset under the cup.
    pub offset: Pose,
    /// The tool pose, `base_from_tool`.
    pub tool: Pose,
    /// The target pose, as the symmetric pose needing the least wrist turn.
    pub target: Pose,
}

/// The ports a push node reads to build a [`HeldPlacement`].
pub struct HeldPlacementPorts<'a> {
    /// `target`.
    pub target: &'a Input<Pose>,
    /// `held_object`.
    pub held_object: &'a Input<ObjectEstimate>,
    /// `object_from_tool`.
    pub object_from_tool: &'a Input<Pose>,
    /// `model`.
    pub model: &'a Input<String>,
    /// `bin`.
    pub bin: &'a Input<String>,
}

/// Reads the ports and the workcell into a [`HeldPlacement`].
pub fn held_placement(
    ctx: &TickContext<'_>,
    ports: HeldPlacementPorts<'_>,
) -> Result<HeldPlacement, NodeError> {
    let workcell = workcell(ctx)?;
    let (model, bin) = model_and_bin(
        workcell,
        optional(ctx, ports.model)?,
        optional(ctx, ports.bin)?,
    )?;
    let offset = held_offset(
        workcell,
        optional(ctx, ports.held_object)?,
        optional(ctx, ports.object_from_tool)?,
    )?;
    let tool = tool_pose(workcell)?;
    let target = equivalent_target(&model, &ports.target.get(ctx)?, &offset, &tool);
    Ok(HeldPlacement {
        model,
        bin,
        offset,
        tool,
        target,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic_bin::{SyntheticBin, soap};
    use crate::{AdaptivePushParams, adaptive_push, wall_penetration};
    use tightpack_workcell::nalgebra::Translation3;

    /// Cells 0 and 1 of the grid placed, the corner cell 2 (+x −y) to fill next, 4.5 mm from
    /// both walls; the capture taken with the object held 8 cm above the target does not show
    /// the walls beside it (the held object, cup and wrist hide them).
    fn corner_target() -> (Bin, Vec<Point3<f64>>, Pose, Pose) {
        let model = soap();
        let targets = SyntheticBin::grid_targets(&model);
        let synthetic = SyntheticBin {
            hx: 0.1395,
            hy: 0.0945,
            wall: 0.08,
            objects: vec![targets[0], targets[1]],
        };
        let on_a_wall =
            |p: &Point3<f64>| p.x.abs() >= synthetic.hx - 1e-9 || p.y.abs() >= synthetic.hy - 1e-9;
        let captured = synthetic
            .cloud(&model)
            .into_iter()
            .filter(|p| !(on_a_wall(p) && p.x > 0.03 && p.y < 0.0))
            .collect();
        let bin = synthetic.bin();
        let held = Translation3::new(0.0, 0.0, 0.08) * targets[2];
        (bin, captured, targets[2], held)
    }

    #[test]
    fn a_target_at_the_bin_edge_keeps_its_pre_push_out_of_a_wall_the_camera_did_not_see() {
        let model = soap();
        let (bin, captured, target, held) = corner_target();
        let params = AdaptivePushParams::paper(model.size.z, 0.0125);
        // What broke: on the capture alone, the neighbour at −x repels the box into the unseen
        // +x wall, and the object is lowered onto the wall's top edge.
        let seen_only = without_held(captured.clone(), &model, &held, 0.01);
        let plan = adaptive_push(&seen_only, &target, &model, &params).expect("a plan");
        assert!(
            wall_penetration(&model, &plan.pre_push, &bin) > 0.005,
            "{:?}",
            plan.pre_push.translation
        );
        // With the walls from the scene, the pre-push pose stays inside the bin and clear of
        // the neighbour (4.5 mm of room to the walls: the expansion shrinks or the box leaves
        // along the free +y side).
        let obstacles = push_obstacles(captured, &model, &held, &bin);
        let plan = adaptive_push(&obstacles, &target, &model, &params).expect("a plan");
        assert_eq!(wall_penetration(&model, &plan.pre_push, &bin), 0.0);
        assert!(crate::pre_push_is_free(&plan, &model, &obstacles, &params));
        assert!(plan.epsilon < params.epsilon, "ε = {}", plan.epsilon);
        assert!(plan.pre_push.translation.y > target.translation.y - 1e-9);
    }
}
