//! How the sensing nodes reach the hardware: the tree's `Workcell` resource, a camera capture,
//! the arm's tool pose, and a Failure that leaves its reason on the blackboard.

use tightpack_bt::{NodeError, Output, Status, TickContext};
use tightpack_workcell::hardware::{TrueObject, Workcell};
use tightpack_workcell::{CuboidModel, Pose, RgbdFrame};

/// The workcell of the tree's resources.
pub fn workcell<'a>(ctx: &TickContext<'a>) -> Result<&'a Workcell, NodeError> {
    ctx.resource::<Workcell>()
}

/// Writes `message` to the `reason` output and returns Failure (a perception outcome, not a
/// fault of the node).
pub fn fail(
    ctx: &mut TickContext<'_>,
    reason: &Output<String>,
    message: impl ToString,
) -> Result<Status, NodeError> {
    let message = message.to_string();
    ctx.explain_failure("sensing", &message);
    reason.set(ctx, message)?;
    Ok(Status::Failure)
}

/// Captures a frame from the camera named `camera`, or says why not.
pub fn capture(workcell: &Workcell, camera: &str) -> Result<RgbdFrame, String> {
    let handle = workcell.cameras.get(camera).ok_or_else(|| {
        let known: Vec<&str> = workcell.cameras.keys().map(String::as_str).collect();
        format!(
            "no camera `{camera}` in the workcell (cameras: {})",
            known.join(", ")
        )
    })?;
    let mut camera_lock = handle.lock().map_err(|_| {
        format!("camera `{camera}` is unusable: a thread panicked while holding it")
    })?;
    camera_lock.capture().map_err(|e| e.to_string())
}

/// The arm's current tool pose.
pub fn tool_pose(workcell: &Workcell) -> Result<Pose, String> {
    let arm = workcell
        .arm
        .lock()
        .map_err(|_| "the arm is unusable: a thread panicked while holding it".to_string())?;
    Ok(arm.tool_pose())
}

/// The true objects and the held one, in simulation.
pub fn ground_truth(workcell: &Workcell) -> Result<(Vec<TrueObject>, Option<usize>), String> {
    let truth = workcell.ground_truth.as_ref().ok_or_else(|| {
        "mode `oracle` needs ground truth, which only a simulated workcell has".to_string()
    })?;
    let truth = truth
        .lock()
        .map_err(|_| "ground truth is unusable: a thread panicked while holding it".to_string())?;
    Ok((truth.objects(), truth.held_object()))
}

/// The camera looking into `bin`, or the one named by `camera`.
pub fn camera_name(
    workcell: &Workcell,
    bin: &str,
    camera: Option<String>,
) -> Result<String, String> {
    match camera {
        Some(name) => Ok(name),
        None => workcell
            .scene
            .camera_for_bin(bin)
            .map(|c| c.name.clone())
            .ok_or_else(|| format!("no camera looks into bin `{bin}`; set the `camera` port")),
    }
}

/// The models named in a comma-separated list, or every model of the scene for `None`.
pub fn models(workcell: &Workcell, names: Option<String>) -> Result<Vec<CuboidModel>, String> {
    let scene = &workcell.scene;
    match names {
        None => Ok(scene.objects.iter().map(|o| o.model.clone()).collect()),
        Some(list) => list
            .split(',')
            .map(|n| {
                scene.model(n.trim()).cloned().ok_or_else(|| {
                    let known: Vec<&str> = scene
                        .objects
                        .iter()
                        .map(|o| o.model.name.as_str())
                        .collect();
                    format!(
                        "no object model `{}` in the scene (models: {})",
                        n.trim(),
                        known.join(", ")
                    )
                })
            })
            .collect(),
    }
}
