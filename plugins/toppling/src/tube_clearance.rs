//! Whether the tube behind the cup keeps clear of the bins' walls through a toppling motion.
//!
//! The arm check ([`tightpack_workcell::robot::ArmLineCheck`]) leaves the compliant tool body
//! out. Tipping a bar onto its narrow face tilts the tool by `θ = atan(s / z)` (63°), and over
//! a patch near a wall the tilted tube then leans on the wall's top edge: the cup, dragged
//! sideways, lags behind the flange and the arm's protective stop trips on the retreat.

use tightpack_workcell::Pose;
use tightpack_workcell::robot::{ToolTube, WorkcellObstacles};

/// Poses checked on each segment between two waypoints, its end included (the arc's waypoints
/// are `θ / arc_steps`, about 8°, apart).
pub const TUBE_SAMPLES_PER_SEGMENT: usize = 4;

/// `Ok` when `tube` clears every box of `obstacles` at every waypoint of the tool and between
/// them (on the straight line each segment is, position and rotation interpolated); otherwise
/// the first box it meets and where, in words.
pub fn tube_clear_along(
    tube: &ToolTube,
    waypoints: &[Pose],
    obstacles: &WorkcellObstacles,
) -> Result<(), String> {
    let meets = |pose: &Pose| tube.first_obstacle_met(pose, obstacles);
    if let Some(first) = waypoints.first()
        && let Some(what) = meets(first)
    {
        return Err(format!("waypoint 0: the tool's tube meets {what}"));
    }
    for (k, pair) in waypoints.windows(2).enumerate() {
        for i in 1..=TUBE_SAMPLES_PER_SEGMENT {
            let at = i as f64 / TUBE_SAMPLES_PER_SEGMENT as f64;
            if let Some(what) = meets(&pair[0].lerp_slerp(&pair[1], at)) {
                return Err(format!(
                    "segment to waypoint {}: the tool's tube meets {what} at {:.0}% of the segment",
                    k + 1,
                    at * 100.0
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::{Translation3, UnitQuaternion, Vector3};
    use tightpack_workcell::robot::RobotModel;
    use tightpack_workcell::scene::Scene;

    fn tube() -> ToolTube {
        ToolTube::of_robot(&RobotModel::iiwa14().expect("the compiled-in URDF"))
            .expect("the iiwa's tool has a tube")
    }

    /// The tool top-down with its lip 35 mm above the default source bin's floor, `offset_y`
    /// from its centre along the bin's y, then tilted by `angle` about the bin's x axis (the
    /// tube leans towards the bin's −y for a positive angle).
    fn tilted_over_the_floor(scene: &Scene, offset_y: f64, angle: f64) -> Vec<Pose> {
        let bin = scene.bin(&scene.source_bin).expect("a source bin");
        let at = bin.base_from_bin * Translation3::new(0.0, offset_y, 0.035);
        let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let square = Pose::from_parts(
            Translation3::from(at.translation.vector),
            bin.base_from_bin.rotation * down,
        );
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle);
        let tilted = Pose::from_parts(square.translation, square.rotation * tilt);
        vec![square, tilted]
    }

    #[test]
    fn a_tube_tilted_in_the_middle_of_the_bin_clears_the_walls() {
        let scene = Scene::default_embedded();
        let obstacles = WorkcellObstacles::of_scene(&scene);
        let motion = tilted_over_the_floor(&scene, 0.0, 63f64.to_radians());
        assert_eq!(tube_clear_along(&tube(), &motion, &obstacles), Ok(()));
    }

    #[test]
    fn a_tube_tilted_over_a_wall_is_refused_by_name() {
        let scene = Scene::default_embedded();
        let obstacles = WorkcellObstacles::of_scene(&scene);
        // 13 cm from the bin's centre, 7 cm from its −y wall: the tube, 135 mm long and tilted
        // 63° towards that wall, reaches 12 cm across at a height below the wall's top.
        let toward_wall = tilted_over_the_floor(&scene, -0.13, 63f64.to_radians());
        let err = tube_clear_along(&tube(), &toward_wall, &obstacles).expect_err("the wall");
        assert!(
            err.starts_with("segment to waypoint 1: the tool's tube meets wall -y of bin `source`"),
            "{err}"
        );
        // Tilted the other way, towards the middle, it clears.
        let away = tilted_over_the_floor(&scene, -0.13, -63f64.to_radians());
        assert_eq!(tube_clear_along(&tube(), &away, &obstacles), Ok(()));
    }
}
