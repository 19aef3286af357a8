//! The V5 baseline's release: above the target's centre, high enough for the object however
//! it hangs under the cup (the baseline does not know), with the tool's orientation left as it
//! is (no orientation adjustment).

use tightpack_workcell::nalgebra::{Point3, Translation3};
use tightpack_workcell::{CuboidModel, Pose};

/// The tool pose for dropping over `target`: its xy, at the target's floor height plus the
/// model's largest edge plus `clearance`, in the orientation of `current_tool`.
pub fn drop_above_pose(
    model: &CuboidModel,
    target: &Pose,
    current_tool: &Pose,
    clearance: f64,
) -> Pose {
    let centre = Point3::from(target.translation.vector);
    // The target's floor: its centre less half its vertical extent.
    let m = target.rotation.to_rotation_matrix();
    let half_height: f64 = (0..3).map(|i| m[(2, i)].abs() * model.size[i] / 2.0).sum();
    let floor = centre.z - half_height;
    let z = floor + model.size.max() + clearance;
    Pose::from_parts(
        Translation3::new(centre.x, centre.y, z),
        current_tool.rotation,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::Vector3;
    use tightpack_workcell::pose::top_down_pose;

    #[test]
    fn drop_height_clears_the_longest_edge_and_keeps_the_orientation() {
        let model = crate::test_models::soap_bar();
        let target = Pose::translation(0.6, 0.1, 0.115);
        let tool = top_down_pose(Vector3::new(0.3, 0.0, 0.4), 0.7);
        let drop = drop_above_pose(&model, &target, &tool, 0.02);
        // Floor at 0.1; + 0.09 + 0.02.
        assert!((drop.translation.vector - Vector3::new(0.6, 0.1, 0.21)).norm() < 1e-12);
        assert_eq!(drop.rotation, tool.rotation);
    }
}
