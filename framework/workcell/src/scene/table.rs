//! The table the robot and the bins stand on, as one box.

use nalgebra::Vector3;

use super::Scene;
use crate::Pose;

/// Thickness of the table top, metres.
pub const TABLE_THICKNESS: f64 = 0.05;
/// How far the table reaches beyond the robot base and the bins, metres.
pub const TABLE_MARGIN: f64 = 0.5;

/// The table top as a box `(base_from_box, half_extents)`: its top face at the scene's table
/// height, reaching [`TABLE_MARGIN`] beyond the robot base and every bin.
pub fn table_box(scene: &Scene) -> (Pose, Vector3<f64>) {
    // Start from the robot's footprint (the base is at the origin of the base frame).
    let (mut lo, mut hi) = (Vector3::zeros(), Vector3::zeros());
    for bin in &scene.bins {
        let f = bin.floor_centre();
        let c = Vector3::new(f.x, f.y, 0.0);
        let r = bin.inner_size.xy().norm() / 2.0 + bin.wall_thickness;
        lo = lo.inf(&(c - Vector3::new(r, r, 0.0)));
        hi = hi.sup(&(c + Vector3::new(r, r, 0.0)));
    }
    let centre = (lo + hi) / 2.0;
    let half = (hi - lo) / 2.0 + Vector3::new(TABLE_MARGIN, TABLE_MARGIN, TABLE_THICKNESS / 2.0);
    let pose = Pose::translation(
        centre.x,
        centre.y,
        scene.table_height - TABLE_THICKNESS / 2.0,
    );
    (pose, half)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_under_the_base_and_every_bin() {
        let scene = Scene::default_embedded();
        let (pose, half) = table_box(&scene);
        assert!((pose.translation.z + half.z - scene.table_height).abs() < 1e-12);
        for p in [nalgebra::Point3::origin()]
            .into_iter()
            .chain(scene.bins.iter().map(|b| b.floor_centre()))
        {
            let q = pose.inverse_transform_point(&p);
            assert!(q.x.abs() < half.x - 0.2 && q.y.abs() < half.y - 0.2);
        }
    }
}
