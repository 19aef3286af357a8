//! Where the tool must be to put the held object at a target pose: the target composed with
//! the object's offset under the cup, choosing among the box's symmetric equivalents the one
//! nearest the tool's current orientation (a box turned by a half turn about its vertical
//! axis is the same placement, and a smaller wrist turn is easier to reach).

use tightpack_workcell::nalgebra::{Translation3, Vector3};
use tightpack_workcell::{CuboidModel, Pose};

/// The tool pose that holds the object (at `object_from_tool` from the tool) at `target`
/// raised by `clearance`, among the symmetric equivalents of `target` the one whose tool
/// orientation is nearest `current_tool` while the cup points down as at the pick.
pub fn release_tool_pose(
    model: &CuboidModel,
    target: &Pose,
    object_from_tool: &Pose,
    current_tool: &Pose,
    clearance: f64,
) -> Pose {
    let raised = Translation3::new(0.0, 0.0, clearance) * target;
    let cup_axis_now = current_tool.rotation * Vector3::z();
    let mut best: Option<(f64, Pose)> = None;
    for symmetry in model.symmetry_group() {
        let object = raised * symmetry;
        let tool = object * object_from_tool;
        let cup_axis = tool.rotation * Vector3::z();
        // Only equivalents that keep the cup pointing the way it points now (down, for a
        // top-down pick): the others would turn the object over.
        let axis_change = (cup_axis - cup_axis_now).norm();
        let turn = tool.rotation.angle_to(&current_tool.rotation);
        let cost = axis_change * 10.0 + turn;
        if best.as_ref().is_none_or(|(c, _)| cost < *c - 1e-12) {
            best = Some((cost, tool));
        }
    }
    best.map_or(raised * object_from_tool, |(_, p)| p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::UnitQuaternion;
    use tightpack_workcell::pose::top_down_pose;

    #[test]
    fn the_offset_under_the_cup_is_carried_to_the_target() {
        let model = crate::test_models::soap_bar();
        // Picked 1 cm off centre along the object's x, cup on the top face.
        let object = Pose::translation(0.4, 0.0, 0.3);
        let tool = top_down_pose(Vector3::new(0.41, 0.0, 0.315), 0.0);
        let object_from_tool = object.inverse() * tool;
        let target = Pose::translation(0.6, 0.2, 0.015);
        let release = release_tool_pose(&model, &target, &object_from_tool, &tool, 0.005);
        // The object ends at the target (+5 mm): the tool is over the same off-centre point
        // of it, or the point mirrored by the half turn, whichever needs less wrist turn.
        let placed = release * object_from_tool.inverse();
        let sym_ok = model.symmetry_group().iter().any(|g| {
            ((Translation3::new(0.0, 0.0, 0.005) * target * g)
                .translation
                .vector
                - placed.translation.vector)
                .norm()
                < 1e-12
        });
        assert!(sym_ok);
        assert!((placed.translation.vector - Vector3::new(0.6, 0.2, 0.02)).norm() < 1e-12);
        assert!((release.translation.vector - Vector3::new(0.61, 0.2, 0.035)).norm() < 1e-12);
        assert!((release.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn a_half_turned_target_is_reached_without_turning_the_wrist() {
        let model = crate::test_models::soap_bar();
        let object = Pose::translation(0.4, 0.0, 0.3);
        let tool = top_down_pose(Vector3::new(0.4, 0.0, 0.315), 0.0);
        let object_from_tool = object.inverse() * tool;
        let target = Pose::from_parts(
            Translation3::new(0.6, 0.2, 0.015),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
        );
        let release = release_tool_pose(&model, &target, &object_from_tool, &tool, 0.0);
        assert!(release.rotation.angle_to(&tool.rotation) < 1e-9);
    }
}
